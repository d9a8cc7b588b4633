#pragma once
// Runs a deck through the interpreter in this process and returns what it printed on the screen,
// so that a test can compare it with what LAMMPS (lmp, Debian's 29Sep2021 build) printed for the
// same deck. Each runner has its own scratch directory for the files a deck includes, jumps to
// or prints into; decks name them through ${dir}, a string variable set before the deck runs.
//
//   DeckRunner r;
//   r.write("inc.in", "print hi\n");
//   EXPECT_EQ(r.run("include ${dir}/inc.in\n"), "hi\n");
//
// An error ends the output with "ERROR: deck:LINE: message"; `quit N` ends it with "QUIT N".
#include "input/Interpreter.h"
#include "output/Output.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <unistd.h>

namespace granula::test {

class DeckRunner {
public:
    DeckRunner() {
        const ::testing::TestInfo* info = ::testing::UnitTest::GetInstance()->current_test_info();
        std::string name =
            info ? std::string(info->test_suite_name()) + "." + info->name() : std::string("deck");
        for (char& c : name)
            if (c == '/') c = '_';
        dir = std::filesystem::temp_directory_path() /
              ("granula-" + name + "-" + std::to_string(::getpid()) + "-" +
               std::to_string(counter()++));
        std::filesystem::remove_all(dir);
        std::filesystem::create_directories(dir);
    }
    ~DeckRunner() {
        std::error_code ec;
        std::filesystem::remove_all(dir, ec);
    }
    DeckRunner(const DeckRunner&) = delete;
    DeckRunner& operator=(const DeckRunner&) = delete;

    /// Writes a file into the scratch directory; returns its full path.
    std::string write(const std::string& name, const std::string& text) const {
        const std::filesystem::path p = dir / name;
        std::ofstream f(p, std::ios::binary);
        f << text;
        return p.string();
    }
    /// The text of a file in the scratch directory ("<missing>" when absent).
    std::string read(const std::string& name) const {
        std::ifstream f(dir / name, std::ios::binary);
        if (!f) return "<missing>";
        std::ostringstream s;
        s << f.rdbuf();
        return s.str();
    }
    bool exists(const std::string& name) const { return std::filesystem::exists(dir / name); }

    /// Runs `deck` as the file "deck" would be run (jump SELF works: the stream can seek) and
    /// returns the screen text. `echo`: "none", "screen", "log" or "both", as -echo.
    std::string run(const std::string& deck, const std::string& echo = "log") {
        const std::string screen = (dir / "screen.txt").string();
        {
            Output out;
            out.set_screen(screen);
            std::string tail;
            try {
                Interpreter interp(out);
                interp.echo_screen = echo == "screen" || echo == "both";
                interp.echo_log = echo == "log" || echo == "both";
                interp.variables().command({"dir", "string", dir.string()});
                std::istringstream in(deck);
                interp.stream(in, "deck");
            } catch (const LocatedError& e) {
                tail = std::string("ERROR: ") + e.what() + "\n";
            } catch (const QuitRequest& q) {
                tail = "QUIT " + std::to_string(q.status) + "\n";
            }
            out.screen(tail);
            out.flush();
        }
        std::ifstream f(screen, std::ios::binary);
        std::ostringstream s;
        s << f.rdbuf();
        return s.str();
    }

    /// The message of the error a deck ends with ("" when it ran to the end).
    std::string error(const std::string& deck) {
        const std::string text = run(deck);
        const std::size_t at = text.rfind("ERROR: ");
        return at == std::string::npos ? std::string() : text.substr(at);
    }

    std::filesystem::path dir;

private:
    static int& counter() {
        static int n = 0; // test-only: distinct scratch directories within one process
        return n;
    }
};

} // namespace granula::test
