// fix halt (LAMMPS's syntax): the run ends after the first step that is a multiple of N on which
// the condition holds; `error continue` lets the deck go on, `error hard` is an error; bad input
// names the offending word.
#include "tests/fix/ProtocolDeck.h"
#include "tests/support/TempDir.h"

#include <gtest/gtest.h>

#include <fstream>
#include <regex>
#include <sstream>

namespace granula::test {
namespace {

TEST(FixHalt, RunEndsOnTheFirstCheckedStepWhereTheConditionHolds) {
    ProtocolDeck d;
    d.one_disc(1e-5);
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
        d.one_disc(1e-5);
        d.run(
            fmt::format("fix stop all halt 4 step {} {} error continue message no", c.op, c.value));
        d.run("run 100");
        EXPECT_EQ(d.sim().step, c.expected_end) << "operator " << c.op;
    }
}

TEST(FixHalt, ErrorHardStopsTheDeckWithAnError) {
    ProtocolDeck d;
    d.one_disc(1e-5);
    d.run("variable s equal step");
    d.run("fix stop all halt 5 v_s > 12 error hard");
    const std::string e = d.error("run 100");
    EXPECT_NE(e.find("Fix halt condition"), std::string::npos) << e;
    EXPECT_NE(e.find("stop"), std::string::npos) << e;
    EXPECT_EQ(d.sim().step, 15);
}

TEST(FixHalt, BadInputNamesTheWord) {
    ProtocolDeck d;
    d.one_disc(1e-5);
    EXPECT_NE(d.error("fix h all halt 10 v_s => 3").find("'=>'"), std::string::npos);
    EXPECT_NE(d.error("fix h all halt 0 v_s > 3").find("'0'"), std::string::npos);
    EXPECT_NE(d.error("fix h all halt 10 v_s > 3 error sometimes").find("sometimes"),
              std::string::npos);
    EXPECT_NE(d.error("fix h all halt 10 v_s > 3 colour red").find("colour"), std::string::npos);
    d.run("fix h all halt 10 v_nothing > 3");
    EXPECT_NE(d.error("run 10").find("nothing"), std::string::npos);
}

/// The screen text of `lines` run on one disc, with a progress line at every 64th step.
std::string screen_of_run(const std::vector<std::string>& lines) {
    TempDir dir;
    const std::string path = (dir.path / "screen.txt").string();
    {
        ProtocolDeck d;
        d.out.set_screen(path);
        d.one_disc(1e-5);
        d.sim().progress.interval_seconds = 0.0;
        d.sim().progress.sample_seconds = 0.0;
        for (const std::string& line : lines) d.run(line);
        d.out.set_screen("none"); // closes the file
    }
    std::ifstream f(path);
    std::ostringstream text;
    text << f.rdbuf();
    return text.str();
}

TEST(FixHalt, ProgressLineShowsTheAttributeTowardItsTarget) {
    const std::string screen =
        screen_of_run({"variable x equal step*0.01", "fix stop all halt 10 v_x >= 5 error continue",
                       "run 100000000"});
    // e.g. "  progress: x 4.40e+00 of 5.00e+00 (87%)  step 448  ...  0:00:00 elapsed  ... left"
    const std::regex line(
        R"(  progress: x \d\.\d\de[+-]\d\d of 5\.00e\+00 \(\d+%\)  step \d+  )"
        R"(\d+ steps/s  \d+:\d\d:\d\d elapsed  (\d+:\d\d:\d\d left|time left unknown)\n)");
    EXPECT_TRUE(std::regex_search(screen, line)) << screen;
    EXPECT_NE(screen.find("progress: x 4.40e+00 of 5.00e+00 (87%)  step 448"), std::string::npos)
        << screen; // the check of step 440 read at step 448: 4.4 of 5, from 0.1 (the first check,
                   // step 10)
    EXPECT_EQ(screen.find("of 100000000"), std::string::npos) << screen;
    EXPECT_NE(screen.find("Run stopped early at step 500: fix stop halt condition v_x >= 5 met "
                          "with value 5\n"),
              std::string::npos)
        << screen;
}

TEST(FixHalt, ProgressLineOfAnEqualityShowsStepsAndTimeOnly) {
    const std::string screen =
        screen_of_run({"variable settled equal step>=300",
                       "fix other all halt 10 v_settled == 1 error continue", "run 100000000"});
    EXPECT_NE(screen.find("progress: step 256  "), std::string::npos) << screen;
    EXPECT_NE(screen.find("elapsed  (halt when settled == 1)\n"), std::string::npos) << screen;
    EXPECT_EQ(screen.find("%"), std::string::npos) << screen;
    EXPECT_EQ(screen.find("left"), std::string::npos) << screen;
}

TEST(FixHalt, ProgressFollowsTheFirstOrderedHalt) {
    const std::string screen = screen_of_run(
        {"variable y equal step", "variable z equal step*2",
         "fix a all halt 10 v_y == -1 error continue", "fix b all halt 10 v_z > 400 error continue",
         "fix c all halt 10 step > 1000 error continue", "run 100000000"});
    EXPECT_NE(screen.find("progress: z "), std::string::npos) << screen;
    EXPECT_EQ(screen.find("progress: y "), std::string::npos) << screen;
    EXPECT_EQ(screen.find("halt when"), std::string::npos) << screen;
}

TEST(FixHalt, WithoutHaltTheProgressLineCountsTheRunsSteps) {
    const std::string screen = screen_of_run({"run 200"});
    EXPECT_NE(screen.find("progress:  32.0%  step 64 of 200"), std::string::npos) << screen;
    EXPECT_EQ(screen.find("Run stopped early"), std::string::npos) << screen;
}

} // namespace
} // namespace granula::test
