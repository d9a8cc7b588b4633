// The narrow phase's certificates in pair_style polygon/shadow (ShadowCertificate, motion
// clocks advanced per grain each step): a pile of study hexagons falling into a box, through
// impacts, sliding, neighbour rebuilds, pairs leaving and entering reach, and wall contacts,
// must follow exactly the same trajectory with and without certificates, while most contacting
// pairs do run on one. Without certificates every pair takes the general path (collide() and
// pair_points); with them most take the pair kernel's register path (certified_contact), so the
// same comparison checks that path's forces too.
#include "styles/pair/polygon_shadow.h"
#include "support/Scene.h"
#include "support/Trajectory.h"

#include <gtest/gtest.h>

#include <algorithm>

#include <memory>
#include <random>

using namespace granula;

namespace {

struct Pile : test::Scene {
    explicit Pile(bool certify, bool wide = true) {
        pair_style("polygon/shadow");
        pair("kn 1e5 mu 0.5 damping 0.3");
        box(-6, 6, 0, 40);
        const int shape = hexagon_shape(0.3);
        std::mt19937_64 rng(20261215);
        std::uniform_real_distribution<double> u(0.0, 1.0);
        for (int row = 0; row < 8; ++row)
            for (int col = 0; col < 5; ++col)
                grain(shape, {-4.4 + 2.2 * col + 0.3 * u(rng), 1.2 + 2.3 * row}, 0.8 + 0.2 * u(rng),
                      6.3 * u(rng), 1.0, {8.0 * (u(rng) - 0.5), -4.0 * u(rng)},
                      20.0 * (u(rng) - 0.5));
        integrator("verlet");
        gravity(1.0, 0.0, -1.0);
        dt(2e-4);
        poly().use_certificates(certify);
        poly().use_wide_kernel(wide);
    }
    PolygonShadowPair& poly() { return dynamic_cast<PolygonShadowPair&>(*sim.pair); }
};

} // namespace

TEST(PolygonShadowCertificate, TrajectoryIsTheFullSearchOneBitForBit) {
    Pile with(true), without(false);
    with.setup();
    without.setup();
    std::size_t most_certified = 0, contacts_then = 0, most_reference = 0;
    for (int block = 0; block < 40; ++block) {
        with.step(500);
        without.step(500);
        if (with.poly().certified_pairs() > most_certified) {
            most_certified = with.poly().certified_pairs();
            contacts_then = with.poly().spring_count();
        }
        EXPECT_EQ(without.poly().certified_pairs(), 0u);
        EXPECT_EQ(without.poly().reference_certified_pairs(), 0u);
        EXPECT_LE(with.poly().reference_certified_pairs(), with.poly().certified_pairs());
        most_reference = std::max(most_reference, with.poly().reference_certified_pairs());
    }
    EXPECT_TRUE(test::same_trajectory(with.sim.grains, without.sim.grains));
    EXPECT_GT(with.sim.neighbors.builds, 5); // the pile did move and rebuild
    // The settled pile: the contacting pairs run on certificates (springs count points; a pair
    // has one or two).
    EXPECT_GT(most_certified, contacts_then / 3);
    EXPECT_GT(most_certified, 20u);
    // and most of them evaluate no edge at all (ShadowCertificate::reference): the trajectory
    // above is the full search's with them.
    EXPECT_GT(most_reference, most_certified / 2);
    // and most of those take the register path (certified_contact): the trajectory above is the
    // general path's with them.
    EXPECT_GT(with.poly().register_path_pairs(), with.poly().reference_certified_pairs() / 2);
    EXPECT_EQ(without.poly().register_path_pairs(), 0u);
    RecordProperty("certified_pairs", static_cast<int>(most_certified));
    RecordProperty("points_then", static_cast<int>(contacts_then));
    RecordProperty("reference_certified_pairs", static_cast<int>(most_reference));
}

TEST(PolygonShadowCertificate, AVX2PairLoopIsTheBaselineOneBitForBit) {
    // The pair loop compiled twice (rows, rows_avx2): the AVX2 build must not contract or reorder
    // any operation, so both follow the same trajectory through impacts, sliding and rebuilds.
    if (!PolygonShadowPair::wide_kernel_available()) GTEST_SKIP() << "no AVX2 on this CPU";
    Pile wide(true, true), baseline(true, false);
    wide.setup();
    baseline.setup();
    std::size_t most_register_path = 0; // the kernels did run the register path
    for (int block = 0; block < 40; ++block) {
        wide.step(500);
        baseline.step(500);
        most_register_path = std::max(most_register_path, wide.poly().register_path_pairs());
    }
    EXPECT_TRUE(test::same_trajectory(wide.sim.grains, baseline.sim.grains));
    EXPECT_GT(wide.sim.neighbors.builds, 5);
    EXPECT_GT(most_register_path, 20u);
}
