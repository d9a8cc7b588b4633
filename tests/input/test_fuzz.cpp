// Bad input never crashes: the hand-made corpus in tests/input/fuzz_corpus (truncated, binary,
// unbalanced, hostile formats, huge numbers, circular variables) and a few hundred decks of
// random tokens of the deck language must each run to the end or stop with one located error
// ("ERROR: deck:LINE: ..."), and never throw anything else out of the interpreter.
#include "input/DeckRunner.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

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

} // namespace
} // namespace granula::test
