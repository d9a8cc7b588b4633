// The scene commands through the real interpreter: each does what its doc page says, and bad
// input is an error naming the offending word (never a crash).
#include "input/Interpreter.h"
#include "output/Output.h"
#include "run/Simulation.h"
#include "styles/pair/clump.h"
#include "support/Deck.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <numbers>

namespace granula {
namespace {

struct Deck : test::Deck {
    void scene() {
        run("units si");
        run("dimension 2");
        run("region box block 0 1 0 1");
        run("create_box box");
        run("create_grains single 0.2 0.2 shape disc size 0.05 density 2000");
        run("create_grains single 0.5 0.5 shape disc size 0.05 density 2000");
        run("create_grains single 0.8 0.8 shape clump alpha 0.3 size 0.06 density 2000");
        run("pair_style clump");
        run("pair_coeff * * kn 1e6 mu 0.3 damping 0.1");
    }
};

#define EXPECT_ERROR_NAMES(deck, line, word)                                                       \
    EXPECT_NE((deck).error(line).find(word), std::string::npos) << (deck).error(line)

TEST(SceneCommands, UnitsAndDimension) {
    Deck d;
    d.run("units si");
    d.run("dimension 2");
    EXPECT_ERROR_NAMES(d, "units lj", "'lj'");
    EXPECT_ERROR_NAMES(d, "dimension 3", "'3'");
}

TEST(SceneCommands, RegionErrors) {
    Deck d;
    EXPECT_ERROR_NAMES(d, "region r sphere 0 0 1", "'sphere'");
    EXPECT_ERROR_NAMES(d, "region r block 1 0 0 1", "xhi");
    EXPECT_ERROR_NAMES(d, "region r block 0 1 0 x", "'x'");
    EXPECT_ERROR_NAMES(d, "create_box nowhere", "'nowhere'");
    d.run("region r block 0 1 0 2");
    EXPECT_ERROR_NAMES(d, "region r block 0 1 0 1", "'r'");
    EXPECT_ERROR_NAMES(d, "create_box r walls xlo top", "'top'");
    d.run("create_box r walls xlo ylo");
    EXPECT_TRUE(d.sim().box.wall[xlo].exists);
    EXPECT_FALSE(d.sim().box.wall[xhi].exists);
    EXPECT_DOUBLE_EQ(d.sim().box.height(), 2.0);
}

TEST(SceneCommands, GroupAndSet) {
    Deck d;
    d.scene();
    Simulation& sim = d.sim();
    d.run("region low block 0 0.6 0 0.6");
    d.run("group low region low");
    d.run("group high subtract all low");
    d.run("group one id 1");
    const std::uint32_t low = sim.groups.bit("low"), high = sim.groups.bit("high");
    EXPECT_TRUE(sim.grains.mask[0] & low);
    EXPECT_TRUE(sim.grains.mask[1] & low);
    EXPECT_FALSE(sim.grains.mask[2] & low);
    EXPECT_TRUE(sim.grains.mask[2] & high);
    EXPECT_FALSE(sim.grains.mask[1] & sim.groups.bit("one"));
    d.run("set grain 3 x 0.7 vx 1.5 omega 2 mu 0.1 angle 90");
    EXPECT_DOUBLE_EQ(sim.grains.x[2].x, 0.7);
    EXPECT_DOUBLE_EQ(sim.grains.v[2].x, 1.5);
    EXPECT_DOUBLE_EQ(sim.grains.omega[2], 2.0);
    EXPECT_DOUBLE_EQ(sim.grains.mu[2], 0.1);
    EXPECT_NEAR(sim.grains.theta[2], std::numbers::pi / 2, 1e-15);
    d.run("set group low density 1000 size 0.1");
    EXPECT_NEAR(sim.grains.mass[0], 1000 * std::numbers::pi * 0.01, 1e-12);
    EXPECT_NEAR(sim.grains.inertia[0], 0.5 * sim.grains.mass[0] * 0.01, 1e-14);
    EXPECT_ERROR_NAMES(d, "set grain 3 spin 1", "'spin'");
    EXPECT_ERROR_NAMES(d, "set grain 99 vx 1", "99");
    EXPECT_ERROR_NAMES(d, "group g region nowhere", "'nowhere'");
    EXPECT_ERROR_NAMES(d, "group g sphere 1", "'sphere'");
    EXPECT_ERROR_NAMES(d, "group all id 1", "'all'");
}

TEST(SceneCommands, Velocity) {
    Deck d;
    d.scene();
    d.run("velocity all set 1 NULL omega 2");
    EXPECT_DOUBLE_EQ(d.sim().grains.v[1].x, 1.0);
    EXPECT_DOUBLE_EQ(d.sim().grains.v[1].y, 0.0);
    EXPECT_DOUBLE_EQ(d.sim().grains.omega[1], 2.0);
    d.run("velocity all zero linear");
    EXPECT_DOUBLE_EQ(d.sim().grains.v[1].x, 0.0);
    EXPECT_DOUBLE_EQ(d.sim().grains.omega[1], 2.0);
    EXPECT_ERROR_NAMES(d, "velocity all create 1 2", "'create'");
    EXPECT_ERROR_NAMES(d, "velocity all set 1 2 spin 3", "'spin'");
}

TEST(SceneCommands, TimestepCritical) {
    Deck d;
    EXPECT_ERROR_NAMES(d, "timestep 0.1 critical", "critical");
    d.scene();
    d.run("timestep 0.1 critical");
    const double mmin = 2000 * std::numbers::pi * 0.05 * 0.05;
    EXPECT_NEAR(d.sim().dt, 0.1 * std::sqrt(mmin / 1e6), 1e-15);
    EXPECT_ERROR_NAMES(d, "timestep -1", "'-1'");
    EXPECT_ERROR_NAMES(d, "timestep 0.1 fraction", "'fraction'");
}

TEST(SceneCommands, RunUpto) {
    Deck d;
    d.scene();
    d.run("timestep 1e-5");
    d.run("fix move all verlet");
    d.run("run 10 post no");
    EXPECT_EQ(d.sim().step, 10);
    d.run("run 25 upto");
    EXPECT_EQ(d.sim().step, 25);
    EXPECT_NEAR(d.sim().time, 25e-5, 1e-18);
    EXPECT_ERROR_NAMES(d, "run 5 upto", "before the current step");
    EXPECT_ERROR_NAMES(d, "run 5 forever", "'forever'");
}

TEST(SceneCommands, NeighModify) {
    Deck d;
    d.run("neighbor 0.002 bin");
    d.run("neigh_modify every 2 delay 4 check no");
    const NeighborSettings& s = d.sim().neighbors.settings;
    EXPECT_DOUBLE_EQ(s.skin, 0.002);
    EXPECT_EQ(s.every, 2);
    EXPECT_EQ(s.delay, 4);
    EXPECT_FALSE(s.check);
    EXPECT_ERROR_NAMES(d, "neighbor 0.1 nsq", "'nsq'");
    EXPECT_ERROR_NAMES(d, "neigh_modify once yes", "'once'");
    EXPECT_ERROR_NAMES(d, "neigh_modify every 0", "every");
}

TEST(SceneCommands, PairCoeff) {
    Deck d;
    EXPECT_ERROR_NAMES(d, "pair_coeff * * kn 1", "before pair_style");
    EXPECT_ERROR_NAMES(d, "pair_style clmp", "'clmp'");
    d.run("pair_style clump");
    d.run("pair_coeff * * kn 1e6 ktkn 0.5 mu 0.3 damping 0.1");
    d.run("pair_coeff * * mu 0.5");
    auto& pair = dynamic_cast<ClumpPair&>(*d.sim().pair);
    const PairCoefficients& c = pair.coefficients();
    EXPECT_DOUBLE_EQ(c.grain.kn, 1e6);
    EXPECT_DOUBLE_EQ(c.grain.kt, 5e5);
    EXPECT_DOUBLE_EQ(c.grain.mu, 0.5);
    EXPECT_DOUBLE_EQ(c.grain.zeta, 0.1);
    d.run("pair_coeff * wall mu 0");
    EXPECT_DOUBLE_EQ(c.wall.mu, 0.0);
    EXPECT_DOUBLE_EQ(c.wall.kn, 1e6);
    EXPECT_DOUBLE_EQ(c.grain.mu, 0.5);
    EXPECT_ERROR_NAMES(d, "pair_coeff * * stiffness 1", "'stiffness'");
    EXPECT_ERROR_NAMES(d, "pair_coeff 1 1 kn 1", "'1 1'");
    EXPECT_ERROR_NAMES(d, "pair_coeff * * mu -1", "non-negative");
}

TEST(SceneCommands, FixLifecycle) {
    Deck d;
    d.scene();
    d.run("fix g all gravity 9.81 vector 0 -1");
    d.run("fix g all gravity 5 vector 1 0"); // same ID: replaced in place
    ASSERT_EQ(d.sim().fixes.size(), 1u);
    EXPECT_DOUBLE_EQ(d.sim().fixes[0]->vector(0), 5.0);
    EXPECT_ERROR_NAMES(d, "fix_modify g energy yes", "'energy'");
    EXPECT_ERROR_NAMES(d, "fix_modify nope energy yes", "'nope'");
    EXPECT_ERROR_NAMES(d, "fix m all nve", "'nve'");
    EXPECT_ERROR_NAMES(d, "fix m nogroup verlet", "nogroup");
    EXPECT_ERROR_NAMES(d, "fix m all verlet extra", "'extra'");
    EXPECT_ERROR_NAMES(d, "fix g all gravity 9.81 spherical 0 -1", "'spherical'");
    d.run("unfix g");
    EXPECT_TRUE(d.sim().fixes.empty());
    EXPECT_ERROR_NAMES(d, "unfix g", "'g'");
}

TEST(SceneCommands, ComputeLifecycle) {
    Deck d;
    d.scene();
    d.run("compute z all coordination");
    EXPECT_ERROR_NAMES(d, "compute z all coordination", "'z'");
    EXPECT_ERROR_NAMES(d, "compute w all nosuchstyle", "'nosuchstyle'");
    EXPECT_ERROR_NAMES(d, "compute_modify q extra yes", "'q'");
    d.run("uncompute z");
    EXPECT_TRUE(d.sim().computes.empty());
    EXPECT_ERROR_NAMES(d, "uncompute z", "'z'");
}

TEST(SceneCommands, DumpErrors) {
    Deck d;
    d.scene();
    EXPECT_ERROR_NAMES(d, "dump d all nosuchdump 10 out.txt", "'nosuchdump'");
    EXPECT_ERROR_NAMES(d, "dump d all vtk 0 out.*.vtp", "'0'");
    EXPECT_ERROR_NAMES(d, "undump d", "'d'");
    EXPECT_ERROR_NAMES(d, "dump_modify d every 10", "'d'");
}

} // namespace
} // namespace granula
