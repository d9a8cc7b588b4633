// $x, ${name}, $(expr), $(expr:%fmt): where LAMMPS substitutes and where it does not. Each
// expected string is what `lmp -log none -in deck` (Debian LAMMPS 29Sep2021 - Update 2) printed.
#include "input/DeckRunner.h"

#include <gtest/gtest.h>

namespace granula::test {
namespace {

TEST(Substitution, Forms) {
    DeckRunner r;
    EXPECT_EQ(r.run("variable x index XX\nprint \"$(1+1) and ${x}\"\nprint a$x\n"
                    "variable s index again\nprint \"long-name=${s}x $sx\"\n"),
              "2 and XX\naXX\nlong-name=againx againx\n");
    // lmp 2021: "nested2 16 99 99", "paren 9", "loop-sub 6.00|"
    EXPECT_EQ(r.run("variable x index 9\nvariable b equal 3*4\nvariable n equal 3\n"
                    "print \"nested2 $(v_b+v_n+1) ${x}${x} $x$x\"\nprint \"paren $((1+2)*3)\"\n"
                    "print \"loop-sub $(v_n*2:%.2f)|\"\n"),
              "nested2 16 99 99\nparen 9\nloop-sub 6.00|\n");
    // lmp 2021: "1.500   2.00e+00 0.33"
    EXPECT_EQ(r.run("print \"$(1.5:%.3f) $(2:%10.2e) $(1/3:%.2g)\"\n"), "1.500   2.00e+00 0.33\n");
}

TEST(Substitution, NotInsideQuotesOfTheLine) {
    DeckRunner r;
    // The line keeps "$x" inside quotes; print then substitutes its own text, where single
    // quotes protect again (lmp 2021: "x is '$x' and 9").
    EXPECT_EQ(r.run("variable x index 9\nprint \"x is '$x' and ${x}\"\n"), "x is '$x' and 9\n");
    EXPECT_EQ(r.run("variable x index XX\nprint 'single $x by print'\n"), "single XX by print\n");
    // lmp 2021: "c=$x": an index variable keeps a quoted "$x" as text, and a substituted value
    // is not substituted again
    EXPECT_EQ(r.run("variable x index 5\nvariable c index \"$x\"\nprint \"c=$c\"\n"), "c=$x\n");
}

TEST(Substitution, StringVariablesSubstituteWhenDefined) {
    DeckRunner r;
    // lmp 2021: "q=q5": string-style substitutes its text at definition, even quoted
    EXPECT_EQ(r.run("variable x index 5\nvariable q string \"q$x\"\nvariable x delete\n"
                    "variable x index 7\nprint \"q=$q\"\n"),
              "q=q5\n");
    // lmp 2021: "quoted": the quotes of a string value are quotes of the line it lands in
    EXPECT_EQ(r.run("variable s string '\"quoted\"'\nprint $s\n"), "quoted\n");
}

TEST(Substitution, EqualStyleFormulasAreNotSubstitutedLater) {
    DeckRunner r;
    // lmp 2021: unquoted $x is substituted when the line is read (b=6 after x changes); a
    // quoted "$x" stays in the formula and is an error when evaluated ("Invalid syntax in
    // variable formula")
    EXPECT_EQ(r.run("variable x index 2\nvariable b equal $x*3\nvariable x delete\n"
                    "variable x index 5\nprint \"b=$b\"\n"),
              "b=6\n");
    EXPECT_NE(r.error("variable x index 2\nvariable e equal \"$x+1\"\nprint \"e=$e\"\n")
                  .find("deck:3: Invalid syntax in variable formula"),
              std::string::npos);
}

TEST(Substitution, Errors) {
    DeckRunner r;
    // lmp 2021: "ERROR: Substitution for illegal variable q" / "Invalid immediate variable" /
    // "Incorrect conversion in format string"
    EXPECT_NE(r.error("print $q\n").find("deck:1: Substitution for illegal variable 'q'"),
              std::string::npos);
    EXPECT_NE(r.error("print ${qq}\n").find("Substitution for illegal variable 'qq'"),
              std::string::npos);
    EXPECT_NE(r.error("print \"dollar at end $\"\n").find("Substitution for illegal variable"),
              std::string::npos);
    EXPECT_NE(r.error("print ${abc\n").find("'${abc'"), std::string::npos);
    EXPECT_NE(r.error("print $((1+2)\n").find("Invalid immediate variable"), std::string::npos);
    EXPECT_NE(r.error("print $(1:%d)\n").find("Incorrect conversion in format string"),
              std::string::npos);
}

} // namespace
} // namespace granula::test
