// Issue 29: a long chain of variables without a cycle is reported as reaching the nesting limit,
// not as a variable defined through itself; a true cycle keeps that message.
#include "support/Deck.h"

#include <gtest/gtest.h>

#include <string>

namespace granula {
namespace {

using test::Deck;

std::string chain(int n) {
    std::string deck;
    for (int i = 0; i + 1 < n; ++i)
        deck += "variable a" + std::to_string(i) + " equal v_a" + std::to_string(i + 1) + "+1\n";
    deck += "variable a" + std::to_string(n - 1) + " equal 1\n";
    return deck;
}

TEST(VariableNesting, LongChainReportsTheNestingLimit) {
    Deck d;
    d.run(chain(100));
    const std::string e = d.error("print $(v_a0)");
    EXPECT_NE(e.find("nesting limit of 64"), std::string::npos) << e;
    EXPECT_EQ(e.find("through itself"), std::string::npos) << e;
}

TEST(VariableNesting, ChainWithinTheLimitEvaluates) {
    Deck d;
    d.run(chain(50));
    EXPECT_EQ(d.error("variable check equal v_a0\nprint ${check}"), "no error");
    EXPECT_DOUBLE_EQ(d.in->variable_value("a0"), 50.0);
}

TEST(VariableNesting, TrueCycleIsDefinedThroughItself) {
    Deck d;
    d.run("variable a equal v_b+1\nvariable b equal 2*v_c\nvariable c equal v_a\n");
    const std::string e = d.error("print $(v_a)");
    EXPECT_NE(e.find("is defined through itself"), std::string::npos) << e;
}

} // namespace
} // namespace granula
