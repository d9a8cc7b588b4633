// fix halt (LAMMPS's syntax): the run ends after the first step that is a multiple of N on which
// the condition holds; `error continue` lets the deck go on, `error hard` is an error; bad input
// names the offending word.
#include "tests/fix/ProtocolDeck.h"

#include <gtest/gtest.h>

namespace granula::test {
namespace {

void one_disc(ProtocolDeck& d) {
    d.run("units si");
    d.run("dimension 2");
    d.run("region box block 0 1 0 1");
    d.run("create_box box");
    d.run("create_grains single 0.5 0.5 shape disc size 0.05 density 2000");
    d.run("pair_style clump");
    d.run("pair_coeff * * kn 1e6 mu 0.5 damping 0.1");
    d.run("timestep 1e-5");
    d.run("fix move all verlet");
}

TEST(FixHalt, RunEndsOnTheFirstCheckedStepWhereTheConditionHolds) {
    ProtocolDeck d;
    one_disc(d);
    d.run("variable s equal step");
    d.run("fix stop all halt 10 v_s >= 35 error continue");
    d.run("run 1000");
    EXPECT_EQ(d.sim().step, 40); // 35..39 are not multiples of 10
    EXPECT_DOUBLE_EQ(d.value("f_stop"), 40.0);
    // The deck goes on: the next run starts from step 40 and ends at once (condition still true).
    d.run("unfix stop");
    d.run("run 25");
    EXPECT_EQ(d.sim().step, 65);
}

TEST(FixHalt, ConditionOnAThermoKeywordAndEveryOperator) {
    struct Case {
        const char* op;
        const char* value;
        long long expected_end;
    };
    // step checked every 4: 4 8 12 ...; run 0 -> 100.
    const Case cases[] = {
        {">", "10", 12},  {">=", "12", 12}, {"<", "0", 100}, {"<=", "4", 4},
        {"==", "20", 20}, {"!=", "4", 8},   {"|^", "0", 4}}; // |^: exactly one of (step, 0) is
                                                             // nonzero
    for (const Case& c : cases) {
        ProtocolDeck d;
        one_disc(d);
        d.run(
            fmt::format("fix stop all halt 4 step {} {} error continue message no", c.op, c.value));
        d.run("run 100");
        EXPECT_EQ(d.sim().step, c.expected_end) << "operator " << c.op;
    }
}

TEST(FixHalt, ErrorHardStopsTheDeckWithAnError) {
    ProtocolDeck d;
    one_disc(d);
    d.run("variable s equal step");
    d.run("fix stop all halt 5 v_s > 12 error hard");
    const std::string e = d.error("run 100");
    EXPECT_NE(e.find("Fix halt condition"), std::string::npos) << e;
    EXPECT_NE(e.find("stop"), std::string::npos) << e;
    EXPECT_EQ(d.sim().step, 15);
}

TEST(FixHalt, BadInputNamesTheWord) {
    ProtocolDeck d;
    one_disc(d);
    EXPECT_NE(d.error("fix h all halt 10 v_s => 3").find("'=>'"), std::string::npos);
    EXPECT_NE(d.error("fix h all halt 0 v_s > 3").find("'0'"), std::string::npos);
    EXPECT_NE(d.error("fix h all halt 10 v_s > 3 error sometimes").find("sometimes"),
              std::string::npos);
    EXPECT_NE(d.error("fix h all halt 10 v_s > 3 colour red").find("colour"), std::string::npos);
    d.run("fix h all halt 10 v_nothing > 3");
    EXPECT_NE(d.error("run 10").find("nothing"), std::string::npos);
}

} // namespace
} // namespace granula::test
