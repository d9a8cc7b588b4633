// Issue 29: states that are refused (grains created or moved outside the box, a create_grains
// region wholly outside it) and states that are warned about at a run's setup (grains overlapping
// each other or a wall by more than 5% of the smaller bounding radius). A settled packing of the
// study's protocol gives no warning.
#include "support/Deck.h"
#include "support/TempDir.h"

#include <gtest/gtest.h>

#include <fmt/format.h>

#include <fstream>
#include <sstream>
#include <string>

namespace granula {
namespace {

using test::Deck;

/// A 0.1 x 0.2 box with a disc pair style: the scene of the issue.
void small_box(Deck& d) {
    d.run("units si\ndimension 2\nregion box block 0 0.1 0 0.2\ncreate_box box\n"
          "pair_style clump\npair_coeff * * kn 1e6 mu 0.3 damping 0.1\n");
}

/// Runs `lines` with the log written to a scratch file; returns the log's text.
std::string logged(Deck& d, const test::TempDir& dir, const std::string& lines) {
    const std::string path = (dir.path / "log.txt").string();
    d.out.set_log(path);
    d.run(lines);
    d.out.set_log("none");
    std::ifstream f(path);
    std::ostringstream s;
    s << f.rdbuf();
    return s.str();
}

TEST(BadStates, CreateGrainsSingleOutsideTheBoxIsRefused) {
    Deck d;
    small_box(d);
    const std::string e = d.error("create_grains single 5 5 shape disc size 0.01");
    EXPECT_NE(e.find("(5, 5)"), std::string::npos) << e;
    EXPECT_NE(e.find("[0, 0.1] x [0, 0.2]"), std::string::npos) << e;
    // The centre inside, the bounding circle across the xlo wall.
    const std::string crossing = d.error("create_grains single 0.005 0.1 shape disc size 0.01");
    EXPECT_NE(crossing.find("not inside the box"), std::string::npos) << crossing;
    EXPECT_EQ(d.sim().grains.count(), 0u);
    EXPECT_EQ(d.error("create_grains single 0.05 0.1 shape disc size 0.01"), "no error");
    EXPECT_EQ(d.sim().grains.count(), 1u);
}

TEST(BadStates, CreateGrainsRegionWhollyOutsideTheBoxIsRefused) {
    Deck d;
    small_box(d);
    d.run("region far block 1 2 1 2");
    const std::string e = d.error("create_grains 10 shape disc radius 0.001 seed 3 region far");
    EXPECT_NE(e.find("region 'far'"), std::string::npos) << e;
    EXPECT_NE(e.find("outside the box"), std::string::npos) << e;
    EXPECT_EQ(d.sim().grains.count(), 0u);
}

TEST(BadStates, SetMovingAGrainOutsideTheBoxIsRefused) {
    Deck d;
    small_box(d);
    d.run("create_grains single 0.05 0.1 shape disc size 0.01\n"
          "create_grains single 0.05 0.05 shape disc size 0.01");
    const std::string e = d.error("set grain 2 x 0.5");
    EXPECT_NE(e.find("grain 2 at (0.5, 0.05)"), std::string::npos) << e;
    EXPECT_NE(e.find("outside the box"), std::string::npos) << e;
    EXPECT_EQ(d.error("set grain 2 x 0.06"), "no error");
}

TEST(BadStates, TwoDiscsAtTheSameCentreWarnAtRunWithBothTags) {
    test::TempDir dir;
    Deck d;
    small_box(d);
    d.run("create_grains single 0.05 0.05 shape disc size 0.01 density 2000\n"
          "create_grains single 0.05 0.15 shape disc size 0.01 density 2000\n"
          "create_grains single 0.05 0.05 shape disc size 0.01 density 2000\n"
          "timestep 1e-6\nfix move all verlet");
    const std::string log = logged(d, dir, "run 0");
    EXPECT_NE(log.find("WARNING: Step 0: 1 pairs of grains overlap by more than 5%"),
              std::string::npos)
        << log;
    EXPECT_NE(log.find("grains 1 and 3"), std::string::npos) << log;
    EXPECT_NE(log.find("by 0.02 m (2 of the radius)"), std::string::npos) << log;
    EXPECT_EQ(log.find("overlap a wall"), std::string::npos) << log;
    // Once per run setup.
    const std::string again = logged(d, dir, "run 0");
    EXPECT_EQ(again.find("pairs of grains overlap"), again.rfind("pairs of grains overlap"));
}

TEST(BadStates, TwentyDiscsWithinAMillimetreAndAWallOverlapWarn) {
    test::TempDir dir;
    Deck d;
    small_box(d);
    // Discs of radius 1 mm whose centres lie within 1 mm of (0.05, 0.1).
    for (int k = 0; k < 20; ++k)
        d.run(fmt::format("create_grains single {:.6f} {:.6f} shape disc size 0.001 density 2000",
                          0.0495 + 0.00005 * k, 0.0995 + 0.00005 * ((7 * k) % 20)));
    // A disc moved so that its bounding circle crosses the ylo wall by 40% of its radius.
    d.run("create_grains single 0.02 0.02 shape disc size 0.001 density 2000\n"
          "set grain 21 y 0.0006\ntimestep 1e-7\nfix move all verlet");
    const std::string log = logged(d, dir, "run 0");
    EXPECT_NE(log.find("190 pairs of grains overlap"), std::string::npos) << log;
    EXPECT_NE(log.find("1 grains overlap a wall"), std::string::npos) << log;
    EXPECT_NE(log.find("grain 21 and wall ylo, by 0.0004 m (0.4 of the radius)"), std::string::npos)
        << log;
}

TEST(BadStates, SettledStudyPackingGivesNoOverlapWarning) {
    test::TempDir dir;
    Deck d;
    const std::string study = std::string(GRANULA_SOURCE_DIR) + "/inputs/study";
    const std::string log =
        logged(d, dir,
               "variable shape index clump\nvariable alpha index 0.3\nvariable state index dense\n"
               "variable seed index 3\nvariable N index 100\nvariable thermo_every index 1000000\n"
               "variable tag string bad_states_test\nvariable study index " +
                   study + "\ninclude " + study + "/params.in\ninclude " + study +
                   "/prepare.in\ninclude " + study + "/isotropic.in\nrun 0\n");
    ASSERT_NE(log.find("Time step"), std::string::npos) << log; // runs happened, log written
    EXPECT_EQ(log.find("overlap by more than"), std::string::npos) << log;
    EXPECT_EQ(log.find("overlap a wall"), std::string::npos) << log;
}

} // namespace
} // namespace granula
