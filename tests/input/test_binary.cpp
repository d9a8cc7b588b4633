// The granula binary as users run it: the log it writes is read by LAMMPS's own log parser
// (lammps.formats.LogFile from Debian's python3-lammps), bad input ends with one located error
// line and a non-zero status (never a crash), the command-line flags work as LAMMPS's, and -h
// lists every registered command and style.
#include "api/Command.h"
#include "api/Style.h"
#include "input/DeckRunner.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <map>
#include <numbers>
#include <set>
#include <sstream>
#include <sys/wait.h>

namespace granula::test {
namespace {

struct Result {
    int status = -1;    ///< exit status, -1 when killed by a signal
    std::string output; ///< stdout and stderr together
};

/// Runs `command` in `dir` (a shell command line) and collects its output.
Result run_in(const DeckRunner& r, const std::string& command) {
    const std::string out = (r.dir / "child-output.txt").string();
    const std::string line = "cd '" + r.dir.string() + "' && " + command + " > '" + out + "' 2>&1";
    const int raw = std::system(line.c_str());
    Result res;
    res.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
    res.output = r.read("child-output.txt");
    return res;
}

std::string granula() {
    return std::string("'") + GRANULA_BINARY + "'";
}

// Two discs in free flight (3 apart, radius 1: they never touch in 5 steps of 1e-4 s), so every
// thermo value is known by hand: KE = 2 * 1/2 (pi * 1^2 * 1) (0.5^2 + 0.25^2) = 0.3125 pi.
const char* free_flight_deck = R"(units si
dimension 2
region box block 0 10 0 10
create_box box
create_grains single 3 5 shape disc size 1 density 1
create_grains single 7 5 shape disc size 1 density 1
velocity all set 0.5 0.25
pair_style clump
pair_coeff * * kn 1e6 mu 0.5 damping 0.1
fix 1 all verlet
timestep 1e-4
variable a equal step*0.5
variable b equal 1/3
thermo_style custom step time ke v_a v_b atoms
thermo 2
run 5
thermo_style custom step v_a
thermo 1
run 2
)";

TEST(Binary, LogIsReadByLammpsLogParser) {
    if (std::system("/usr/bin/python3 -c 'import lammps.formats' > /dev/null 2>&1") != 0)
        GTEST_SKIP() << "/usr/bin/python3 has no lammps module (Debian package python3-lammps)";
    DeckRunner r;
    r.write("deck.in", free_flight_deck);
    const Result run = run_in(r, granula() + " -in deck.in -log run.log -screen none");
    ASSERT_EQ(run.status, 0) << run.output;
    r.write("parse.py", R"(from lammps.formats import LogFile
log = LogFile('run.log')
print(len(log.runs), len(log.errors))
for run in log.runs:
    for key in run:
        print(key, ' '.join(repr(v) for v in run[key]))
)");
    const Result parsed = run_in(r, "/usr/bin/python3 parse.py");
    ASSERT_EQ(parsed.status, 0) << parsed.output;
    std::istringstream in(parsed.output);
    int runs = 0, errors = -1;
    in >> runs >> errors;
    ASSERT_EQ(runs, 2) << parsed.output;
    EXPECT_EQ(errors, 0);
    std::map<std::string, std::vector<double>> first, second;
    std::string line;
    std::getline(in, line);
    for (int k = 0; k < 8 && std::getline(in, line); ++k) {
        std::istringstream words(line);
        std::string key;
        words >> key;
        auto& columns = k < 6 ? first : second;
        for (double v; words >> v;) columns[key].push_back(v);
    }
    const double ke = 0.3125 * std::numbers::pi;
    const std::vector<double> steps{0, 2, 4, 5};
    ASSERT_EQ(first["Step"], steps) << parsed.output;
    ASSERT_EQ(first["Time"].size(), 4u);
    ASSERT_EQ(first["KinEng"].size(), 4u);
    ASSERT_EQ(first["v_a"].size(), 4u);
    ASSERT_EQ(first["v_b"].size(), 4u);
    for (std::size_t i = 0; i < 4; ++i) {
        EXPECT_DOUBLE_EQ(first["Time"][i], steps[i] * 1e-4);
        // %12.8g keeps 8 significant digits: 0.9817477
        EXPECT_NEAR(first["KinEng"][i], ke, 5e-8);
        EXPECT_DOUBLE_EQ(first["v_a"][i], steps[i] * 0.5);
        EXPECT_DOUBLE_EQ(first["v_b"][i], 0.33333333);
        EXPECT_DOUBLE_EQ(first["Atoms"][i], 2.0);
    }
    // the second run continues the step count, one line per step
    EXPECT_EQ(second["Step"], (std::vector<double>{5, 6, 7}));
    EXPECT_EQ(second["v_a"], (std::vector<double>{2.5, 3, 3.5}));
    // and the log shows LAMMPS's layout: "%8d" then "%12.8g", each followed by a blank
    const std::string log = r.read("run.log");
    EXPECT_NE(log.find("Step Time KinEng v_a v_b Atoms \n"
                       "       0            0    0.9817477            0   0.33333333        2 \n"),
              std::string::npos)
        << log;
}

TEST(Binary, BadInputIsOneLocatedErrorLine) {
    struct Case {
        const char* deck;
        const char* expected; ///< after "ERROR: deck.in:"
    };
    const Case cases[] = {
        {"print ok\nfrobnicate 1 2\n", "2: Unknown command 'frobnicate'"},
        {"units si\n\npair_style clmp\n", "3: Unknown pair style 'clmp'"},
        {"fix 1 all nosuch\n", "1: Unknown fix style 'nosuch'"},
        {"thermo 1 2\n", "1: Illegal thermo command"},
        {"print ok\nlabel a b\n", "2: Illegal label command"},
        {"include nofile.in\n", "1: Cannot open input script 'nofile.in'"},
        {"variable a index 1\nprint \"$a ${undefined_thing}\"\n",
         "2: Substitution for illegal variable 'undefined_thing'"},
        {"print $(1/0)\n", "1: Divide by 0 in variable formula"},
    };
    DeckRunner r;
    for (const Case& c : cases) {
        r.write("deck.in", c.deck);
        const Result res = run_in(r, granula() + " -in deck.in -log none");
        EXPECT_GT(res.status, 0) << c.deck << res.output;
        EXPECT_NE(res.output.find(std::string("ERROR: deck.in:") + c.expected), std::string::npos)
            << c.deck << res.output;
        // exactly one error line and nothing of a crash
        EXPECT_EQ(res.output.find("ERROR"), res.output.rfind("ERROR")) << res.output;
        EXPECT_EQ(res.output.find("terminate"), std::string::npos) << res.output;
    }
}

TEST(Binary, ErrorInIncludedFileNamesThatFile) {
    DeckRunner r;
    r.write("inner.in", "print inner\n\nvariable x equal\n");
    r.write("deck.in", "print outer\ninclude inner.in\nprint never\n");
    const Result res = run_in(r, granula() + " -in deck.in -log err.log");
    EXPECT_EQ(res.status, 1);
    EXPECT_NE(res.output.find("ERROR: inner.in:3: Illegal variable command"), std::string::npos)
        << res.output;
    EXPECT_EQ(res.output.find("never"), std::string::npos);
    // the log holds the same error line
    EXPECT_NE(r.read("err.log").find("ERROR: inner.in:3:"), std::string::npos);
}

TEST(Binary, GarbageDecksGiveErrorsNotCrashes) {
    DeckRunner r;
    std::string binary("print ok\n");
    for (int c = 0; c < 256; ++c) binary += static_cast<char>((c * 37 + 11) % 256);
    r.write("binary.in", binary);
    r.write("truncated.in", "variable a loop 3\nlabel l\nif \"$a > 1\" then \"print \\\"x");
    r.write("parens.in", "print $(" + std::string(5000, '(') + ")\n");
    for (const char* deck : {"binary.in", "truncated.in", "parens.in"}) {
        const Result res = run_in(r, granula() + " -in " + deck + " -log none");
        EXPECT_GT(res.status, 0) << deck << res.output;
        EXPECT_NE(res.output.find(std::string("ERROR: ") + deck + ":"), std::string::npos)
            << deck << res.output;
    }
}

TEST(Binary, CommandLineFlags) {
    DeckRunner r;
    r.write("deck.in", "variable a index default\nprint \"a=$a\"\nnext a\njump SELF\n");
    // -var makes an index variable the deck's own definition does not replace
    Result res = run_in(r, granula() + " -var a 1 2 -in deck.in -log none");
    EXPECT_EQ(res.status, 0);
    EXPECT_NE(res.output.find("a=1\na=2\nTotal wall time"), std::string::npos) << res.output;
    EXPECT_FALSE(r.exists("log.granula")); // -log none
    // the default log, -echo screen, -screen FILE
    res = run_in(r, granula() + " -in deck.in -echo screen -screen screen.txt");
    EXPECT_EQ(res.status, 0);
    EXPECT_EQ(res.output, "");
    // print substitutes its own quoted text, which is not echoed (as lmp -echo screen)
    EXPECT_NE(r.read("screen.txt").find("variable a index default\nprint \"a=$a\"\na=default\n"),
              std::string::npos)
        << r.read("screen.txt");
    EXPECT_NE(r.read("log.granula").find("a=default\n"), std::string::npos);
    // -screen none: nothing on the screen; stdin as the deck
    r.write("stdin.in", "print \"from stdin $x\"\n");
    res = run_in(r, granula() + " -log none -var x 7 < stdin.in");
    EXPECT_NE(res.output.find("from stdin 7\n"), std::string::npos) << res.output;
    res = run_in(r, granula() + " -log none -screen none -var x 7 < stdin.in");
    EXPECT_EQ(res.output, "");
    // jump SELF cannot re-read standard input
    r.write("loop.in", "print \"a=$a\"\nnext a\njump SELF\n");
    res = run_in(r, granula() + " -log none -var a 1 2 < loop.in");
    EXPECT_EQ(res.status, 1);
    EXPECT_NE(res.output.find("a=1\nERROR: stdin:3: Cannot jump SELF"), std::string::npos)
        << res.output;
    // quit N is the exit status
    r.write("quit.in", "quit 3\n");
    EXPECT_EQ(run_in(r, granula() + " -in quit.in -log none").status, 3);
    // bad flags
    res = run_in(r, granula() + " -bogus");
    EXPECT_EQ(res.status, 1);
    EXPECT_NE(res.output.find("'-bogus'"), std::string::npos);
    res = run_in(r, granula() + " -echo loud");
    EXPECT_NE(res.output.find("'loud'"), std::string::npos);
    res = run_in(r, granula() + " -in no_such_deck.in -log none");
    EXPECT_EQ(res.status, 1);
    EXPECT_NE(res.output.find("ERROR: no_such_deck.in: Cannot open input script"),
              std::string::npos)
        << res.output;
}

TEST(Binary, HelpListsEveryRegisteredCommandAndStyle) {
    DeckRunner r;
    const Result res = run_in(r, granula() + " -h");
    ASSERT_EQ(res.status, 0);
    std::istringstream in(res.output);
    std::set<std::string> words;
    for (std::string w; in >> w;) words.insert(w);
    for (const char* name : {"clump", "polygon/shadow", "verlet", "variable", "thermo_style",
                             "jump", "run", "coordination", "vtk"})
        EXPECT_TRUE(words.count(name)) << name << " missing from granula -h:\n" << res.output;
    // every name in every registry of this build (the test binary links the same styles)
    std::vector<std::string> all;
    auto add = [&](const std::vector<std::string>& names) {
        all.insert(all.end(), names.begin(), names.end());
    };
    add(CommandRegistry::instance().names());
    add(PairRegistry::instance().names());
    add(FixRegistry::instance().names());
    add(ComputeRegistry::instance().names());
    add(DumpRegistry::instance().names());
    ASSERT_GT(all.size(), 20u);
    for (const std::string& n : all) EXPECT_TRUE(words.count(n)) << n;
}

} // namespace
} // namespace granula::test
