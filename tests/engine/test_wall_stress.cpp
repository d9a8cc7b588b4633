// Thermo wall keywords: the stress s<wall> is the sum of the normal contact forces on that wall
// divided by its length (the distance between the two walls across it), f<wall> the force, and
// n<wall> the number of contact points, on static cases where the forces are known by hand.
#include "support/Scene.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace granula::test {
namespace {

TEST(WallStress, DiscSqueezedBetweenTwoWalls) {
    // Overlap h on each side: each side wall carries kn h over the box height.
    Scene s;
    const double h = 2e-3, kn = 1e6, height = 3.0;
    s.box(-1.0 + h, 1.0 - h, 0.0, height);
    s.pair("kn 1e6 mu 0.5 damping 0.2");
    s.disc({0.0, 1.5}, 1.0);
    s.integrator("verlet");
    s.dt(1e-5);
    s.setup();
    const double expected = kn * h / height;
    EXPECT_NEAR(*s.sim.keyword("sxlo"), expected, 1e-9 * expected);
    EXPECT_NEAR(*s.sim.keyword("sxhi"), expected, 1e-9 * expected);
    EXPECT_NEAR(*s.sim.keyword("fxlo"), kn * h, 1e-9 * kn * h);
    EXPECT_EQ(*s.sim.keyword("sylo"), 0.0);
    EXPECT_EQ(*s.sim.keyword("nxlo"), 1.0);
    EXPECT_EQ(*s.sim.keyword("nyhi"), 0.0);
    EXPECT_NEAR(*s.sim.keyword("lx"), 2.0 - 2.0 * h, 1e-15);
    s.step(100); // symmetric: stays put
    EXPECT_NEAR(*s.sim.keyword("sxlo"), expected, 1e-6 * expected);
}

TEST(WallStress, SettledPileCarriesItsWeightOnTheFloor) {
    // 3 layers of discs settle under gravity, frictionless, normal damping 0.7: at rest the floor
    // carries the whole weight, sylo = sum(m g) / width, and equals the sum of the contact table's
    // floor forces over the width.
    Scene s;
    const double width = 1.0, g = 9.81;
    s.box(0, width, 0, 1.0);
    s.pair("kn 1e5 mu 0 damping 0.7");
    double weight = 0.0;
    for (int layer = 0; layer < 3; ++layer)
        for (int k = 0; k < 9; ++k) {
            const double r = (k + layer) % 2 ? 0.045 : 0.04;
            const int row = s.disc({0.05 + 0.105 * k + 0.02 * layer, 0.05 + 0.1 * layer}, r, 100.0);
            weight += s.sim.grains.mass[row] * g;
        }
    s.gravity(g, 0.0, -1.0);
    s.record_contacts();
    s.integrator("verlet");
    s.dt(0.1 * std::sqrt(s.sim.min_grain_mass() / 1e5));
    s.setup();
    s.step(40000);
    ASSERT_LT(s.sim.kinetic_energy(), 1e-9 * weight * 0.04) << "the pile must be at rest";
    const double sylo = *s.sim.keyword("sylo");
    EXPECT_NEAR(sylo, weight / width, 1e-4 * weight / width);
    double floor = 0.0;
    int points = 0;
    for (const ContactPoint& p : s.sim.contacts.points)
        if (p.with_wall() && p.wall_side() == ylo) floor += p.fn, ++points;
    EXPECT_NEAR(sylo * width, floor, 1e-12 * floor);
    EXPECT_EQ(*s.sim.keyword("nylo"), static_cast<double>(points));
    EXPECT_EQ(*s.sim.keyword("syhi"), 0.0);
}

} // namespace
} // namespace granula::test
