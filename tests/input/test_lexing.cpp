// Lines, comments, '&' continuation and the three kinds of quotes, as LAMMPS reads them. The
// expected strings of the deck cases are what `lmp -log none -in deck` (Debian LAMMPS 29Sep2021 -
// Update 2) printed for the same deck; the unit cases check the pieces the decks rely on.
#include "core/Error.h"
#include "input/DeckRunner.h"
#include "input/Lexer.h"

#include <gtest/gtest.h>

#include <sstream>

namespace granula::test {
namespace {

std::vector<std::string> lines_of(const std::string& text) {
    std::istringstream in(text);
    LineReader reader(in);
    std::vector<std::string> out;
    while (auto line = reader.next()) out.push_back(line->text);
    return out;
}

TEST(Lexing, ContinuationJoinsLinesAndCountsPhysicalLines) {
    std::istringstream in("a &\nb\nc&\nd   \n\ne\n");
    LineReader reader(in);
    auto l1 = reader.next();
    ASSERT_TRUE(l1);
    EXPECT_EQ(l1->text, "a b"); // '&' dropped, the next line appended right there
    EXPECT_EQ(l1->first_line, 1);
    auto l2 = reader.next();
    ASSERT_TRUE(l2);
    EXPECT_EQ(l2->text, "cd");
    EXPECT_EQ(l2->first_line, 3);
    auto l3 = reader.next();
    ASSERT_TRUE(l3);
    EXPECT_EQ(l3->text, "");
    EXPECT_EQ(l3->first_line, 5);
    auto l4 = reader.next();
    ASSERT_TRUE(l4);
    EXPECT_EQ(l4->text, "e");
    EXPECT_EQ(l4->first_line, 6);
    EXPECT_FALSE(reader.next());
}

TEST(Lexing, TripleQuotesSpanLines) {
    // a line with an odd number of """ continues, keeping one character after its text
    EXPECT_EQ(lines_of("print \"\"\"one\ntwo   \nthree\"\"\"\nnext\n"),
              (std::vector<std::string>{"print \"\"\"one\ntwo three\"\"\"", "next"}));
}

TEST(Lexing, CommentsOutsideQuotesOnly) {
    EXPECT_EQ(strip_comment("print hi # note"), "print hi ");
    EXPECT_EQ(strip_comment("print \"a # b\" # c"), "print \"a # b\" ");
    EXPECT_EQ(strip_comment("print 'a # b'"), "print 'a # b'");
    EXPECT_EQ(strip_comment("print \"\"\"a \" # b\"\"\" # c"), "print \"\"\"a \" # b\"\"\" ");
    EXPECT_EQ(strip_comment("#"), "");
}

TEST(Lexing, WordsAndQuotes) {
    using W = std::vector<std::string>;
    EXPECT_EQ(split_words("  a\tb  c "), (W{"a", "b", "c"}));
    EXPECT_EQ(split_words("print \"a b\" 'c d' \"\"\"e \"f\" g\"\"\""),
              (W{"print", "a b", "c d", "e \"f\" g"}));
    EXPECT_EQ(split_words("say 'x \"y\"' \"it's\""), (W{"say", "x \"y\"", "it's"}));
    // a quote inside a word is an ordinary character
    EXPECT_EQ(split_words("a\"b\"c"), (W{"a\"b\"c"}));
    EXPECT_EQ(split_words(""), W{});
    EXPECT_THROW(split_words("print \"abc"), InputError);
    EXPECT_THROW(split_words("print 'abc"), InputError);
    EXPECT_THROW(split_words("print \"\"\"abc"), InputError);
    EXPECT_THROW(split_words("print \"a\"b"), InputError);
}

TEST(Lexing, DecksAsLammpsPrintsThem) {
    DeckRunner r;
    // lmp 2021 output for each deck
    EXPECT_EQ(r.run("# a comment\nprint \"hash # inside double\" # trailing comment\n"),
              "hash # inside double\n");
    EXPECT_EQ(r.run("print 'hash # inside single'\n"), "hash # inside single\n");
    EXPECT_EQ(r.run("print \"\"\"triple # quote\"\"\"\n"), "triple # quote\n");
    EXPECT_EQ(r.run("print \"joined &\n   line\"\n"), "joined    line\n");
    EXPECT_EQ(r.run("print joined&\nword\n"), "joinedword\n");
    EXPECT_EQ(r.run("variable t string \"\"\"multi\nline\"\"\"\nprint \"${t}\"\n"),
              "multi\nline\n");
    EXPECT_EQ(r.run("print \"\"\"line1\nline2   \nline3\"\"\"\n"), "line1\nline2 line3\n");
    EXPECT_EQ(r.run("print \"   spaced   \"\n"), "   spaced   \n");
    EXPECT_EQ(r.run("print \"it's fine\"\nprint 'say \"hi\"'\nprint a\"b\"c\n"),
              "it's fine\nsay \"hi\"\na\"b\"c\n");
    EXPECT_EQ(r.run("print \"a &\nb\"\n"), "a b\n");
    // a continued comment swallows the next line (lmp 2021 prints only "shown")
    EXPECT_EQ(r.run("# comment &\nprint hidden\nprint shown\n"), "shown\n");
}

TEST(Lexing, QuoteErrorsNameTheLine) {
    DeckRunner r;
    // lmp 2021: "ERROR: Input line quote not followed by white-space" and
    // "ERROR: Unbalanced quotes in input line"
    EXPECT_NE(r.error("print ok\nprint \"a\"b\n")
                  .find("deck:2: Input line quote not followed by "
                        "white-space"),
              std::string::npos);
    EXPECT_NE(r.error("\n\nprint \"abc\n").find("deck:3: Unbalanced quotes in input line"),
              std::string::npos);
    EXPECT_NE(r.error("print 'abc\n").find("Unbalanced quotes"), std::string::npos);
    EXPECT_NE(r.error("print \"\"\"abc\n").find("Unbalanced quotes"), std::string::npos);
    // the error of a continued command names its first line
    EXPECT_NE(r.error("print ok\nprint one &\n  two\n").find("deck:2:"), std::string::npos);
}

TEST(Lexing, EchoShowsEachLineAndEachSubstitution) {
    DeckRunner r;
    // lmp 2021 with -echo screen
    EXPECT_EQ(r.run("variable x index XX\nprint a$x\nprint \"\"\"triple $x\"\"\"\n", "screen"),
              "variable x index XX\nprint a$x\nprint aXX\naXX\nprint \"\"\"triple $x\"\"\"\n"
              "triple XX\n");
    EXPECT_EQ(r.run("variable x index 9\nvariable y index \"$x\"\nvariable z string $y\n"
                    "print \"$z\"\n",
                    "screen"),
              "variable x index 9\nvariable y index \"$x\"\nvariable z string $y\n"
              "variable z string $x\n9\nprint \"$z\"\n9\n");
    // echo log (the default) writes nothing on the screen
    EXPECT_EQ(r.run("print hi\n", "log"), "hi\n");
}

} // namespace
} // namespace granula::test
