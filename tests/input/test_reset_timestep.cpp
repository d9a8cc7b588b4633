// reset_timestep N (LAMMPS's command): the step becomes N, the time goes on, the trajectory is
// unchanged; refused while a dump or a fix ave/time keeps a schedule in absolute steps.
#include "tests/fix/ProtocolDeck.h"

#include <gtest/gtest.h>

#include <cstring>

namespace granula::test {
namespace {

void sample(ProtocolDeck& d) {
    d.loose_sample(40, "clump alpha 0.3", 1e7, 0.5);
    d.run("velocity all set 0.4 0.3 omega 20"); // grains hit each other and the walls
    d.run("run 300");
}

TEST(ResetTimestep, StepBecomesNTimeGoesOnTrajectoryUnchanged) {
    ProtocolDeck plain, reset;
    sample(plain);
    sample(reset);
    const double time_before = reset.value("time");
    reset.run("reset_timestep 0");
    EXPECT_EQ(reset.sim().step, 0);
    EXPECT_EQ(reset.value("step"), 0.0);
    EXPECT_EQ(reset.value("time"), time_before);
    plain.run("run 700");
    reset.run("run 700");
    EXPECT_EQ(reset.sim().step, 700);
    EXPECT_EQ(plain.sim().step, 1000);
    const auto& a = plain.sim().grains;
    const auto& b = reset.sim().grains;
    EXPECT_GT(plain.value("nbuild"), 2.0); // the trajectory crossed neighbour rebuilds
    EXPECT_EQ(plain.value("nbuild"), reset.value("nbuild"));
    // collisions happened: some grain launched at +0.4 m/s now moves left
    bool bounced = false;
    for (std::size_t r = 0; r < b.count(); ++r) bounced = bounced || b.v[r].x < 0.0;
    EXPECT_TRUE(bounced);
    // Neighbour rebuilds follow the same schedule, so every grain is where it is without the reset.
    ASSERT_EQ(a.count(), b.count());
    for (std::size_t r = 0; r < a.count(); ++r) {
        EXPECT_EQ(std::memcmp(&a.x[r], &b.x[r], sizeof a.x[r]), 0) << "row " << r;
        EXPECT_EQ(std::memcmp(&a.v[r], &b.v[r], sizeof a.v[r]), 0) << "row " << r;
    }
}

TEST(ResetTimestep, RefusedWhileADumpOrAFixAveTimeIsDefined) {
    ProtocolDeck d;
    sample(d);
    d.run("variable s equal step");
    d.run("fix av all ave/time 10 1 10 v_s");
    EXPECT_NE(d.error("reset_timestep 0").find("fix 'av' (ave/time)"), std::string::npos);
    d.run("unfix av");
    d.run("dump vis all vtk 100 /tmp/granula-reset-timestep-test.*.vtp");
    EXPECT_NE(d.error("reset_timestep 0").find("dump 'vis'"), std::string::npos);
    d.run("undump vis");
    EXPECT_EQ(d.error("reset_timestep 0"), "no error");
}

TEST(ResetTimestep, BadInputIsNamed) {
    ProtocolDeck d;
    sample(d);
    EXPECT_NE(d.error("reset_timestep").find("reset_timestep N"), std::string::npos);
    EXPECT_NE(d.error("reset_timestep -5").find("'-5'"), std::string::npos);
    EXPECT_NE(d.error("reset_timestep ten").find("ten"), std::string::npos);
    EXPECT_NE(d.error("reset_timestep 0 1").find("'1'"), std::string::npos);
}

} // namespace
} // namespace granula::test
