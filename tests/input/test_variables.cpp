// Every variable style and LAMMPS's redefinition rules. Each expected string is what
// `lmp -log none -in deck` (Debian LAMMPS 29Sep2021 - Update 2) printed for the same deck.
#include "input/DeckRunner.h"

#include <gtest/gtest.h>

#include <cstdlib>

namespace granula::test {
namespace {

TEST(Variables, IndexKeepsItsFirstDefinitionAndNextAdvances) {
    DeckRunner r;
    EXPECT_EQ(r.run("variable a index x y z\nvariable a index q\nprint \"a=$a\"\nnext a\n"
                    "print \"a=$a\"\n"),
              "a=x\na=y\n");
}

TEST(Variables, LoopAndPad) {
    DeckRunner r;
    // lmp 2021: "n=1", "p=08" (pad to the digits of 12), "q=01"
    EXPECT_EQ(r.run("variable n loop 3\nprint \"n=$n\"\nvariable p loop 8 12 pad\n"
                    "print \"p=$p\"\nvariable q loop 12 pad\nprint \"q=$q\"\n"),
              "n=1\np=08\nq=01\n");
    EXPECT_EQ(r.run("variable p loop 9 10 pad\nprint $p\nnext p\nprint $p\n"), "09\n10\n");
    // lmp 2021: "ERROR: Illegal variable command" for each
    EXPECT_NE(r.error("variable a loop 0\n").find("Illegal variable command"), std::string::npos);
    EXPECT_NE(r.error("variable a loop 5 3\n").find("Illegal variable command"), std::string::npos);
    EXPECT_NE(r.error("variable a loop 1 3 pod\n").find("'pod'"), std::string::npos);
    EXPECT_NE(r.error("variable a loop x\n").find("'x'"), std::string::npos);
}

TEST(Variables, StringAndEqualAreReplaced) {
    DeckRunner r;
    EXPECT_EQ(r.run("variable s string hello\nvariable s string world\nprint \"s=$s\"\n"
                    "variable e equal 2*3\nvariable e equal 2*4\nprint \"e=$e ${e} v=$(v_e+1)\"\n"),
              "s=world\ne=8 8 v=9\n");
}

TEST(Variables, FormatGetenvInternal) {
    DeckRunner r;
    ::setenv("GRANULA_TEST_VAR", "/some/where", 1);
    ::unsetenv("GRANULA_TEST_NO_SUCH_VAR");
    // lmp 2021: "f=[    8.0000]", "h=[]", "i=1.5" (an internal variable keeps its first value)
    EXPECT_EQ(r.run("variable e equal 2*4\nvariable f format e %10.4f\nprint \"f=[$f]\"\n"
                    "variable g getenv GRANULA_TEST_VAR\nprint \"g=$g\"\n"
                    "variable h getenv GRANULA_TEST_NO_SUCH_VAR\nprint \"h=[$h]\"\n"
                    "variable i internal 1.5\nvariable i internal 2.5\nprint \"i=$i\"\n"),
              "f=[    8.0000]\ng=/some/where\nh=[]\ni=1.5\n");
    // lmp 2021: "f=2.000$x": text around the conversion is kept, not substituted
    EXPECT_EQ(r.run("variable x index 9\nvariable e equal 2\nvariable f format e \"%.3f$x\"\n"
                    "print \"f=$f\"\n"),
              "f=2.000$x\n");
    // lmp 2021: "ERROR: Incorrect conversion in format string"
    EXPECT_NE(r.error("variable b equal 1\nvariable a format b %d\n").find("Incorrect conversion"),
              std::string::npos);
    EXPECT_NE(r.error("variable b equal 1\nvariable a format b %g\n").find("Incorrect conversion"),
              std::string::npos);
}

TEST(Variables, DeleteAndRedefine) {
    DeckRunner r;
    EXPECT_EQ(r.run("variable s string x\nvariable s delete\nvariable s index again\n"
                    "print \"s=$s\"\nvariable w world one\nprint \"w=$w\"\n"),
              "s=again\nw=one\n");
    EXPECT_NE(r.error("variable s index x\nvariable s delete\nprint $s\n")
                  .find("Substitution for illegal variable 's'"),
              std::string::npos);
}

TEST(Variables, RedefinitionRules) {
    DeckRunner r;
    // lmp 2021: "ERROR: Cannot redefine variable as a different style" for each of these
    for (const char* deck :
         {"variable a string x\nvariable a equal 1\n", "variable a index x\nvariable a equal 1\n",
          "variable a equal 1\nvariable a string 1\n",
          "variable a equal 1\nvariable a internal 5\n",
          "variable a internal 1\nvariable a equal 5\n"})
        EXPECT_NE(r.error(deck).find("Cannot redefine variable as a different style"),
                  std::string::npos)
            << deck;
    // lmp 2021 prints "1" for both: index and loop never replace an existing variable
    EXPECT_EQ(r.run("variable a loop 3\nvariable a index 7\nprint $a\n"), "1\n");
    EXPECT_EQ(r.run("variable a equal 1\nvariable a index 5\nprint $a\n"), "1\n");
}

TEST(Variables, NamesAndArguments) {
    DeckRunner r;
    // lmp 2021: a name may start with a digit; "ERROR: Variable name 'a-b' must have only
    // alphanumeric characters or underscores"; "ERROR: Illegal variable command"
    EXPECT_EQ(r.run("variable 1a index x\nprint ${1a}\n"), "x\n");
    EXPECT_NE(r.error("variable a-b index 1\n")
                  .find("Variable name 'a-b' must have only alphanumeric characters or "
                        "underscores"),
              std::string::npos);
    EXPECT_NE(r.error("variable a index\n").find("Illegal variable command"), std::string::npos);
    EXPECT_NE(r.error("variable a bogus 1\n").find("'bogus'"), std::string::npos);
    EXPECT_NE(r.error("variable a\n").find("Illegal variable command"), std::string::npos);
}

TEST(Variables, EqualStylePrintsWith15Digits) {
    DeckRunner r;
    // lmp 2021: ${} of an equal-style variable is %.15g, $(...) is %.20g, and v_t inside a
    // formula reads the %.15g text back (so v_t*7 is exactly 1)
    EXPECT_EQ(r.run("variable t equal 1/7\nprint \"t=$t\"\nvariable x equal v_t*7\n"
                    "print \"x=$x\"\nvariable z equal 1e20\nprint \"z=$z $(1e20) $(1e-20)\"\n"
                    "variable big equal 123456789012345678\nprint \"big=${big}\"\n"),
              "t=0.142857142857143\nx=1\nz=1e+20 1e+20 9.9999999999999994515e-21\n"
              "big=1.23456789012346e+17\n");
    EXPECT_EQ(r.run("variable a equal 1/3\nprint \"$a\"\nprint \"${a} $(1/3) $(1/3:%.3f)\"\n"),
              "0.333333333333333\n0.333333333333333 0.33333333333333331483 0.333\n");
    // lmp 2021: "inf", "-0", "20210929" (the LAMMPS version we follow), and the on/off words
    EXPECT_EQ(r.run("print \"$(1e400) $(-0) $(version)\"\n"), "inf -0 20210929\n");
    EXPECT_EQ(r.run("print \"$(yes) $(no) $(on) $(off) $(true) $(false)\"\n"), "1 0 1 0 1 0\n");
}

TEST(Variables, SelfReferenceIsAnErrorNotACrash) {
    DeckRunner r;
    EXPECT_NE(r.error("variable a equal v_a+1\nprint $a\n").find("deck:2"), std::string::npos);
}

} // namespace
} // namespace granula::test
