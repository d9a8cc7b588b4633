// Issue 29: a blown-up state (NaN, infinity) and walls that cross stop the run on the step they
// happen, not at the next periodic check; no restart, data or dump file stores a non-finite state.
#include "support/Deck.h"
#include "support/TempDir.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <sstream>
#include <string>

namespace granula {
namespace {

namespace fs = std::filesystem;
using test::Deck;
using test::TempDir;

std::string scene(double dt) {
    std::ostringstream s;
    s << "units si\n"
         "region box block 0 0.02 0 0.02\n"
         "create_box box\n"
         "create_grains 40 shape clump alpha 0.3 radius 0.001 area_ratio 2 density 2600 seed 7\n"
         "pair_style clump\n"
         "pair_coeff * * kn 1e5 mu 0.5 damping 0.1\n"
         "timestep "
      << dt << "\nfix move all verlet\nfix down all gravity 9.81 vector 0 -1\nthermo 0\n";
    return s.str();
}

TEST(BlowupOnStep, NonFiniteStateStopsTheRunOnItsStep) {
    TempDir dir;
    Deck probe;
    probe.run(scene(1e-5));
    const double tc = probe.sim().critical_timestep();
    ASSERT_GT(tc, 0.0);
    Deck d;
    d.run(scene(5 * tc) + "restart 1000000 " + (dir.path / "ck.*").string());
    const std::string e = d.error("run 900");
    ASSERT_NE(e, "no error") << "a run at 5x the critical time step ended normally";
    EXPECT_NE(e.find("non-finite"), std::string::npos) << e;
    EXPECT_LT(d.sim().step, 900);
    EXPECT_NE(e.find("Step " + std::to_string(d.sim().step) + ":"), std::string::npos) << e;
    // the broken state is not saved as if it were one
    EXPECT_NE(e.find("saving failed"), std::string::npos) << e;
    EXPECT_FALSE(
        fs::exists(dir.path / ("granula." + std::to_string(d.sim().step) + ".failed.restart")));
}

TEST(BlowupOnStep, CrossedWallsStopTheRunOnTheirStep) {
    Deck d;
    d.run(scene(1e-5));
    d.sim().box.wall[xhi].velocity = -0.02 / (10 * 1e-5); // reaches xlo at step 10
    const std::string e = d.error("run 500");
    EXPECT_NE(e.find("walls xlo"), std::string::npos) << e;
    EXPECT_NE(e.find("have crossed"), std::string::npos) << e;
    EXPECT_LE(d.sim().step, 11);
}

TEST(BlowupOnStep, WriteDataRefusesNonFiniteState) {
    TempDir dir;
    Deck d;
    d.run(scene(1e-5));
    d.sim().grains.x[3].y = std::numeric_limits<double>::infinity();
    const fs::path file = dir.path / "state.data";
    const std::string e = d.error("write_data " + file.string());
    EXPECT_NE(e.find("Cannot write data file"), std::string::npos) << e;
    EXPECT_NE(e.find("non-finite position"), std::string::npos) << e;
    EXPECT_FALSE(fs::exists(file));
}

TEST(BlowupOnStep, WriteRestartRefusesNonFiniteState) {
    TempDir dir;
    Deck d;
    d.run(scene(1e-5));
    d.sim().grains.v[3].x = std::numeric_limits<double>::quiet_NaN();
    const fs::path file = dir.path / "state.restart";
    const std::string e = d.error("write_restart " + file.string());
    EXPECT_NE(e.find("Cannot write restart file"), std::string::npos) << e;
    EXPECT_NE(e.find("non-finite velocity"), std::string::npos) << e;
    EXPECT_FALSE(fs::exists(file));
}

TEST(BlowupOnStep, DumpRefusesNonFiniteState) {
    TempDir dir;
    Deck d;
    d.run(scene(1e-5));
    d.sim().grains.omega[3] = std::numeric_limits<double>::quiet_NaN();
    d.run("dump snap all vtk 10 " + (dir.path / "snap.*.vtp").string());
    const std::string e = d.error("run 5");
    EXPECT_NE(e.find("Dump snap cannot write"), std::string::npos) << e;
    EXPECT_NE(e.find("non-finite angular velocity"), std::string::npos) << e;
    EXPECT_FALSE(fs::exists(dir.path / "snap.0.vtp"));
}

} // namespace
} // namespace granula
