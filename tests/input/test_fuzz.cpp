// Bad input never crashes: the hand-made corpus in tests/input/fuzz_corpus (truncated, binary,
// unbalanced, hostile formats, huge numbers, circular variables) and a few hundred decks of
// random tokens of the deck language must each run to the end or stop with one located error
// ("ERROR: deck:LINE: ..."), and never throw anything else out of the interpreter. The real
// decks of inputs/ mutated (a word deleted, a line duplicated, two words swapped, a number made
// huge, negative, nan or garbage, a line cut short) run as child processes of the real binary:
// none may die of a signal, hang, or end other than with exit 0 or one located error.
#include "input/DeckRunner.h"
#include "support/ChildProcess.h"
#include "support/TempDir.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <vector>

#include <csignal>
#include <sys/wait.h>
#include <unistd.h>

namespace granula::test {
namespace {

/// The error line of a run's screen text must name the deck and a line inside it.
void expect_clean(const std::string& screen, const std::string& deck_name, long lines,
                  const std::string& deck) {
    const std::size_t at = screen.rfind("ERROR: ");
    if (at == std::string::npos) return; // ran to the end (or quit)
    const std::string prefix = "ERROR: " + deck_name + ":";
    ASSERT_EQ(screen.compare(at, prefix.size(), prefix), 0) << screen << "\n--- deck:\n" << deck;
    const long line = std::atol(screen.c_str() + at + prefix.size());
    EXPECT_GE(line, 1) << screen;
    EXPECT_LE(line, lines) << screen;
    EXPECT_EQ(screen.back(), '\n');
}

TEST(Fuzz, CorpusGivesLocatedErrors) {
    const std::filesystem::path corpus =
        std::filesystem::path(GRANULA_SOURCE_DIR) / "tests/input/fuzz_corpus";
    int decks = 0;
    for (const auto& entry : std::filesystem::directory_iterator(corpus)) {
        std::ifstream f(entry.path(), std::ios::binary);
        std::ostringstream s;
        s << f.rdbuf();
        const std::string deck = s.str();
        DeckRunner r;
        const std::string screen = r.run(deck);
        const long lines = static_cast<long>(std::count(deck.begin(), deck.end(), '\n')) + 1;
        expect_clean(screen, "deck", lines, deck);
        // every corpus deck but the one made only of continuations is an error
        if (entry.path().filename() != "only_continuations.in") {
            EXPECT_NE(screen.find("ERROR: deck:"), std::string::npos) << entry.path();
        }
        ++decks;
    }
    EXPECT_GE(decks, 10);
}

TEST(Fuzz, RandomTokenDecks) {
    // Tokens of the language that cannot write files, loop for ever or run a simulation.
    const std::vector<std::string> tokens = {"print",
                                             "variable",
                                             "if",
                                             "then",
                                             "elif",
                                             "else",
                                             "next",
                                             "label",
                                             "echo",
                                             "clear",
                                             "thermo",
                                             "thermo_style",
                                             "thermo_modify",
                                             "format",
                                             "line",
                                             "float",
                                             "int",
                                             "custom",
                                             "quit",
                                             "index",
                                             "loop",
                                             "pad",
                                             "equal",
                                             "string",
                                             "format",
                                             "getenv",
                                             "internal",
                                             "delete",
                                             "screen",
                                             "no",
                                             "yes",
                                             "a",
                                             "b",
                                             "x",
                                             "v_a",
                                             "v_b",
                                             "c_x",
                                             "c_x[2]",
                                             "f_y",
                                             "step",
                                             "PI",
                                             "\"",
                                             "'",
                                             "\"\"\"",
                                             "$",
                                             "$a",
                                             "${a}",
                                             "${",
                                             "}",
                                             "$(",
                                             ")",
                                             "(",
                                             "&",
                                             "#",
                                             "\n",
                                             "\n",
                                             "\n",
                                             "1",
                                             "0",
                                             "-1",
                                             "1e308",
                                             "2.5",
                                             "+",
                                             "-",
                                             "*",
                                             "/",
                                             "^",
                                             "%",
                                             "==",
                                             "!=",
                                             "<",
                                             ">=",
                                             "&&",
                                             "||",
                                             "|^",
                                             "!",
                                             ",",
                                             "sqrt(",
                                             "ln(",
                                             "atan2(",
                                             "ternary(",
                                             "random(",
                                             "%.3f",
                                             "%d",
                                             "%s",
                                             "%n",
                                             "%10.4e",
                                             " ",
                                             "\t",
                                             "\x01",
                                             "\xff"};
    std::mt19937 rng(20210929); // fixed: the same decks on every run
    std::uniform_int_distribution<std::size_t> pick(0, tokens.size() - 1);
    std::uniform_int_distribution<int> length(1, 60);
    DeckRunner r;
    int errors = 0;
    for (int d = 0; d < 300; ++d) {
        std::string deck;
        const int n = length(rng);
        for (int k = 0; k < n; ++k) {
            deck += tokens[pick(rng)];
            if (rng() % 3 != 0) deck += ' ';
        }
        const std::string screen = r.run(deck);
        const long lines = static_cast<long>(std::count(deck.begin(), deck.end(), '\n')) + 1;
        expect_clean(screen, "deck", lines, deck);
        if (screen.find("ERROR: deck:") != std::string::npos) ++errors;
    }
    // random soup is nearly always wrong: the errors above were really exercised
    EXPECT_GT(errors, 200);
}

std::vector<std::string> split_lines(const std::string& text) {
    std::vector<std::string> lines;
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);) lines.push_back(line);
    return lines;
}

std::vector<std::string> split_words(const std::string& line) {
    std::vector<std::string> words;
    std::istringstream in(line);
    for (std::string w; in >> w;) words.push_back(w);
    return words;
}

std::string join(const std::vector<std::string>& words) {
    std::string line;
    for (const std::string& w : words) line += (line.empty() ? "" : " ") + w;
    return line;
}

bool is_run_line(const std::string& line) {
    const std::vector<std::string> words = split_words(line);
    return !words.empty() && words[0] == "run";
}

bool is_number(const std::string& w) {
    if (w.empty()) return false;
    char* end = nullptr;
    std::strtod(w.c_str(), &end);
    return end == w.c_str() + w.size();
}

/// One random mutation of `lines`, never of a `run` line: the runs stay as short as the
/// preparation made them, so a deck that runs long is a hang, not a long simulation.
std::vector<std::string> mutate(std::vector<std::string> lines, std::mt19937& rng) {
    std::vector<std::size_t> editable;
    for (std::size_t k = 0; k < lines.size(); ++k)
        if (!is_run_line(lines[k]) && !split_words(lines[k]).empty()) editable.push_back(k);
    if (editable.empty()) return lines;
    const std::size_t at = editable[rng() % editable.size()];
    std::vector<std::string> words = split_words(lines[at]);
    switch (rng() % 5) {
    case 0: // delete a word
        words.erase(words.begin() + static_cast<std::ptrdiff_t>(rng() % words.size()));
        lines[at] = join(words);
        break;
    case 1: // duplicate a line
        lines.insert(lines.begin() + static_cast<std::ptrdiff_t>(at), lines[at]);
        break;
    case 2: // swap two words
        std::swap(words[rng() % words.size()], words[rng() % words.size()]);
        lines[at] = join(words);
        break;
    case 3: { // replace a number (any word when the line has none)
        static const std::vector<std::string> bad = {
            "1e308", "-1e308", "1e30",    "-1",   "-7.5",   "0",
            "nan",   "-nan",   "inf",     "-inf", "1e-300", "99999999999999999999",
            "2.5x",  "@",      "0x1p9999"};
        std::vector<std::size_t> numbers;
        for (std::size_t w = 0; w < words.size(); ++w)
            if (is_number(words[w])) numbers.push_back(w);
        const std::size_t w =
            numbers.empty() ? rng() % words.size() : numbers[rng() % numbers.size()];
        words[w] = bad[rng() % bad.size()];
        lines[at] = join(words);
        break;
    }
    default: // truncate a line
        lines[at].resize(rng() % (lines[at].size() + 1));
        break;
    }
    return lines;
}

/// Runs `deck` with the binary in `dir` (-var N 20 -var steps 20); its wait status, -1 when it
/// was killed after `seconds`.
int run_deck(const std::filesystem::path& dir, const std::string& deck, double seconds) {
    std::ofstream(dir / "deck.in") << deck;
    const pid_t pid = fork();
    if (pid == 0) {
        if (chdir(dir.c_str()) != 0) _exit(126);
        if (!freopen("stdout.txt", "w", stdout) || !freopen("stderr.txt", "w", stderr)) _exit(126);
        execl(GRANULA_BINARY, "granula", "-in", "deck.in", "-log", "none", "-var", "N", "20",
              "-var", "steps", "20", static_cast<char*>(nullptr));
        _exit(127);
    }
    return wait_status(pid, seconds);
}

TEST(Fuzz, MutatedInputDecksInChildProcesses) {
    const std::filesystem::path root(GRANULA_SOURCE_DIR);
    std::vector<std::vector<std::string>> decks;
    for (const char* folder : {"inputs/examples", "inputs/study"})
        for (const auto& entry : std::filesystem::directory_iterator(root / folder)) {
            if (entry.path().extension() != ".in") continue;
            std::vector<std::string> lines = split_lines(read_text(entry.path()));
            for (std::string& line : lines) // every run short: a few steps of a small scene
                if (is_run_line(line)) line = "run 20";
            decks.push_back(std::move(lines));
        }
    ASSERT_GE(decks.size(), 5u);
    TempDir dir;
    std::mt19937 rng(20261225); // fixed: the same decks on every run
    int exits = 0, errors = 0;
    for (int d = 0; d < 300; ++d) {
        std::vector<std::string> lines = decks[static_cast<std::size_t>(d) % decks.size()];
        const int mutations = 1 + static_cast<int>(rng() % 3);
        for (int m = 0; m < mutations; ++m) lines = mutate(std::move(lines), rng);
        std::string deck;
        for (const std::string& line : lines) deck += line + "\n";
        const int status = run_deck(dir.path, deck, 5.0);
        const std::string out = read_text(dir.path / "stdout.txt");
        const std::string context = "\n--- output:\n" + out + "\n--- deck:\n" + deck;
        ASSERT_NE(status, -1) << "hung beyond 5 s" << context;
        ASSERT_FALSE(WIFSIGNALED(status)) << "killed by signal " << WTERMSIG(status) << context;
        ASSERT_TRUE(WIFEXITED(status)) << context;
        const int code = WEXITSTATUS(status);
        if (code == 0) {
            ++exits;
            continue;
        }
        ASSERT_EQ(code, 1) << context;
        ++errors;
        const std::size_t at = out.rfind("ERROR: ");
        ASSERT_NE(at, std::string::npos) << context;
        // one located error: the deck (or a file it includes) and a line number
        const std::size_t colon = out.find(':', at + 7);
        ASSERT_NE(colon, std::string::npos) << context;
        EXPECT_NE(out.compare(at, 7 + 7, "ERROR: command "), 0) << context;
        EXPECT_GE(std::atol(out.c_str() + colon + 1), 1) << context;
    }
    // both outcomes were exercised
    EXPECT_GT(exits, 10);
    EXPECT_GT(errors, 10);
}

} // namespace
} // namespace granula::test
