// pair_style polygon/shadow keeps each grain's bounding radius (size times its shape's) from one
// step to the next, and recomputes the radii only when a size or a shape differs, bit for bit,
// from what they were computed from; while no size changes, the motion clocks (AVX2 kernel)
// leave out their growth term. So a pile of study hexagons growing under fix expand every 3rd
// step (a step that changes the sizes, then two that do not) must use this step's radii at
// every step, and follow the same trajectory, with the same motion clocks bit for bit and the
// same certified pairs, as the baseline kernels, whose clocks always take the growth term.
#include "styles/pair/polygon_shadow.h"
#include "support/Scene.h"
#include "support/Trajectory.h"

#include <gtest/gtest.h>

#include <cstring>
#include <fmt/format.h>
#include <random>

using namespace granula;

namespace {

struct GrowingPile : test::Scene {
    /// A pile falling under gravity g; at g = 0 a still grid the growth alone packs, so that the
    /// growth term is most of the motion clocks' advance.
    GrowingPile(bool wide, double g) {
        pair_style("polygon/shadow");
        pair("kn 1e5 mu 0.5 damping 0.3");
        box(-6, 6, 0, 24);
        const int shape = hexagon_shape(0.3);
        std::mt19937_64 rng(20261221);
        std::uniform_real_distribution<double> u(0.0, 1.0);
        const double speed = g > 0.0 ? 1.0 : 0.0;
        for (int row = 0; row < 6; ++row)
            for (int col = 0; col < 5; ++col)
                grain(shape, {-4.4 + 2.2 * col + 0.1 * u(rng), 1.2 + 2.2 * row}, 0.8 + 0.1 * u(rng),
                      6.3 * u(rng), 1.0, speed * Vec2{2.0 * (u(rng) - 0.5), -2.0 * u(rng)},
                      speed * 4.0 * (u(rng) - 0.5));
        integrator("verlet");
        if (g > 0.0) gravity(g, 0.0, -1.0);
        dt(2e-4);
        // Sizes x (1 + 3 R dt) at the end of every 3rd step (x 1.05 over 5,000 steps at R =
        // 0.05). The target is never reached.
        fix("grow", "all", "expand",
            fmt::format("rate {} target 1e30 every 3", g > 0 ? 0.05 : 0.3));
        poly().use_wide_kernel(wide);
    }
    PolygonShadowPair& poly() { return dynamic_cast<PolygonShadowPair&>(*sim.pair); }
};

} // namespace

TEST(PolygonShadowBounds, BoundsAreThisStepsAtEveryStep) {
    GrowingPile pile(true, 10.0);
    pile.setup();
    const Grains& g = pile.sim.grains;
    const double size_then = g.size[0];
    int changed = 0, kept = 0;
    std::vector<double> sizes_before = g.size;
    for (int step = 0; step < 5000; ++step) {
        pile.step(1); // the forces from the sizes before the step (fix expand: end of step)
        const std::vector<double>& bound = pile.poly().bounds();
        ASSERT_EQ(bound.size(), g.count());
        for (std::size_t i = 0; i < g.count(); ++i) {
            const double expected = sizes_before[i] * pile.sim.shapes[g.shape[i]].bounding_radius;
            ASSERT_EQ(std::memcmp(&bound[i], &expected, sizeof(double)), 0)
                << "grain " << i << " at step " << step;
        }
        (g.size == sizes_before ? kept : changed) += 1;
        sizes_before = g.size;
    }
    // Both kinds of step came, in the fix's ratio, and the grains did grow.
    EXPECT_NEAR(changed, 5000 / 3, 2);
    EXPECT_NEAR(kept, 2 * 5000 / 3, 2);
    EXPECT_GT(g.size[0], 1.04 * size_then);
}

TEST(PolygonShadowBounds, GrowingPileIsTheBaselineOneBitForBit) {
    if (!PolygonShadowPair::wide_kernel_available()) GTEST_SKIP() << "no AVX2 on this CPU";
    GrowingPile wide(true, 0.0), baseline(false, 0.0);
    wide.setup();
    baseline.setup();
    std::size_t most_certified = 0;
    for (int step = 0; step < 10000; ++step) {
        wide.step(1);
        baseline.step(1);
        // The clocks decide which pairs are certified: a clock that missed a growth would keep
        // certificates the baseline one drops.
        const std::vector<double>&ca = wide.poly().motion_clocks(),
              &cb = baseline.poly().motion_clocks();
        ASSERT_EQ(ca.size(), cb.size());
        ASSERT_EQ(std::memcmp(ca.data(), cb.data(), ca.size() * sizeof(double)), 0)
            << "step " << step;
        ASSERT_EQ(wide.poly().certified_pairs(), baseline.poly().certified_pairs())
            << "step " << step;
        most_certified = std::max(most_certified, wide.poly().certified_pairs());
    }
    EXPECT_TRUE(test::same_trajectory(wide.sim.grains, baseline.sim.grains));
    const std::vector<double>&sa = wide.sim.grains.size, &sb = baseline.sim.grains.size;
    EXPECT_EQ(std::memcmp(sa.data(), sb.data(), sa.size() * sizeof(double)), 0);
    EXPECT_GT(most_certified, 20u); // the pile settled into certified contacts
    RecordProperty("most_certified", static_cast<int>(most_certified));
}
