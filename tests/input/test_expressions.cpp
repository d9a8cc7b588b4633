// Equal-style formulas: precedence, associativity, unary operators, logic, every math function,
// and how immediate $(...) values print. Every expected string below is what
// `lmp -log none -in deck` (Debian LAMMPS 29Sep2021 - Update 2) printed for the same deck.
#include "input/DeckRunner.h"

#include <gtest/gtest.h>

namespace granula::test {
namespace {

TEST(Expressions, PrecedenceAndAssociativity) {
    DeckRunner r;
    // lmp 2021: "64 4 1 -1 10 14 3 8": ^ is left-associative in LAMMPS ((2^3)^2), unary minus
    // binds tighter than ^ ((-2)^2), % is fmod (sign of the dividend).
    EXPECT_EQ(r.run("print \"$(2^3^2) $(-2^2) $(7%3) $(-7%3) $(2*3+4) $(2+3*4) $(10-4-3) "
                    "$(64/4/2)\"\n"),
              "64 4 1 -1 10 14 3 8\n");
    // lmp 2021: "1 1 1 9 0.5 1"
    EXPECT_EQ(r.run("print \"$(1+2<4) $(1<2==1) $(1||0&&0) $(-3^2) $(2^-1) $(!1+1)\"\n"),
              "1 1 1 9 0.5 1\n");
}

TEST(Expressions, NegativeBaseWithFractionalExponentIsNanAsLammps) {
    DeckRunner r;
    // lmp 2021 prints "a=-nan b=-512 c=-nan": ^ is C's pow(), real-valued, with no cube root of
    // a negative number and no error
    EXPECT_EQ(r.run("print \"a=$((-8)^(1/3)) b=$((-8)^3) c=$((-8)^0.5)\"\n"),
              "a=-nan b=-512 c=-nan\n");
}

TEST(Expressions, ComparisonsAndLogic) {
    DeckRunner r;
    // lmp 2021: "1 0 1 1 0 1 0 1 0"
    EXPECT_EQ(r.run("print \"$(1<2) $(2<1) $(1<=1) $(2>1) $(1>=2) $(1==1) $(1!=1) $(!0) "
                    "$(!3)\"\n"),
              "1 0 1 1 0 1 0 1 0\n");
    // lmp 2021: "0 1 0 1 0 1 0"
    EXPECT_EQ(r.run("print \"$(1&&0) $(1&&2) $(0||0) $(0||3) $(1|^1) $(1|^0) $(0|^0)\"\n"),
              "0 1 0 1 0 1 0\n");
}

TEST(Expressions, MathFunctions) {
    DeckRunner r;
    // lmp 2021 (immediate variables print with %.20g)
    EXPECT_EQ(r.run("print \"$(sqrt(2)) $(exp(1)) $(ln(10)) $(log(1000)) $(abs(-3.5))\"\n"),
              "1.4142135623730951455 2.7182818284590450908 2.3025850929940459011 3 3.5\n");
    EXPECT_EQ(r.run("print \"$(sin(1)) $(cos(1)) $(tan(1)) $(asin(0.5)) $(acos(0.5)) $(atan(1)) "
                    "$(atan2(1,2))\"\n"),
              "0.84147098480789650488 0.54030230586813976501 1.5574077246549022924 "
              "0.52359877559829892668 1.0471975511965978534 0.785398163397448279 "
              "0.46364760900080609352\n");
    // lmp 2021: round() is floor(x+0.5), so round(-2.5) = -2
    EXPECT_EQ(r.run("print \"$(ceil(2.1)) $(floor(-2.1)) $(round(2.5)) $(round(-2.5)) "
                    "$(round(2.4))\"\n"),
              "3 -3 3 -2 2\n");
    // lmp 2021: "3.141592653589793116 1000 0.5 0.0015000000000000000312 4.2857142857142855874"
    EXPECT_EQ(r.run("print \"$(PI) $(1e3) $(.5) $(1.5e-3) $(3/0.7)\"\n"),
              "3.141592653589793116 1000 0.5 0.0015000000000000000312 4.2857142857142855874\n");
}

TEST(Expressions, TernaryIsAGranulaExtension) {
    // lmp 2021 has no ternary() ("Invalid math/group/special function 'ternary()'"); later
    // LAMMPS versions have it with this meaning.
    DeckRunner r;
    EXPECT_EQ(r.run("print \"$(ternary(1,2,3)) $(ternary(0,2,3)) $(ternary(1>2,4,5))\"\n"),
              "2 3 5\n");
}

TEST(Expressions, StaggerLogfreqStrideAtStepZero) {
    DeckRunner r;
    // lmp 2021 before any box or run (step 0): "10 10 1000" (stagger(100,10) -> 10;
    // logfreq(10,2,10) -> 10 since 0 < 10; stride(1000,2000,100) -> 1000 since 0 < 1000)
    EXPECT_EQ(r.run("print \"$(stagger(100,10)) $(logfreq(10,2,10)) $(stride(1000,2000,100))\"\n"),
              "10 10 1000\n");
}

TEST(Expressions, ThermoKeywordsNeedABox) {
    DeckRunner r;
    // lmp 2021: "ERROR: Variable evaluation before simulation box is defined"
    EXPECT_NE(r.error("print \"$(step)\"\n").find("Variable evaluation before simulation box"),
              std::string::npos);
    EXPECT_NE(r.error("variable a equal ke\nprint $a\n").find("deck:2: Variable evaluation before"),
              std::string::npos);
    const std::string after = r.run("region box block 0 1 0 1\ncreate_box box\n"
                                    "print \"s=$(step) t=$(time)\"\n");
    EXPECT_NE(after.find("s=0 t=0\n"), std::string::npos) << after;
}

TEST(Expressions, RandomAndNormalDrawLammpsNumbers) {
    DeckRunner r;
    // lmp 2021, same seeds: LAMMPS's Marsaglia generator, one generator for the whole deck
    // created by the first call's seed
    EXPECT_EQ(r.run("print \"$(random(0,1,12345)) $(random(0,1,12345)) $(normal(0,1,777)) "
                    "$(random(-5,5,1))\"\n"),
              "0.86995309591293334961 0.010425925254821777344 -0.22060725448637513724 "
              "1.4424842596054077148\n");
}

TEST(Expressions, Errors) {
    DeckRunner r;
    // lmp 2021: "ERROR: Divide by 0 in variable formula"
    EXPECT_NE(r.error("print $(1/0)\n").find("Divide by 0 in variable formula"), std::string::npos);
    // lmp 2021: "ERROR: Sqrt of negative value in variable formula"
    EXPECT_NE(r.error("print $(sqrt(-1))\n").find("Sqrt of negative value"), std::string::npos);
    // lmp 2021: "ERROR: Log of zero/negative value in variable formula"
    EXPECT_NE(r.error("print $(ln(0))\n").find("Log of zero/negative value"), std::string::npos);
    EXPECT_NE(r.error("print $(asin(2))\n").find("Arcsin of invalid value"), std::string::npos);
    EXPECT_NE(r.error("print $(nosuch(2))\n").find("'nosuch()'"), std::string::npos);
    EXPECT_NE(r.error("print $((1+2)\n").find("deck:1"), std::string::npos);
    EXPECT_NE(r.error("print $(1+)\n").find("Invalid syntax in variable formula"),
              std::string::npos);
    EXPECT_NE(r.error("print $(v_nope)\n").find("v_nope"), std::string::npos);
}

} // namespace
} // namespace granula::test
