// pair_style polygon/shadow's refresh writes each grain's block (its world-frame polygon, the
// pair loop's PairGrain record, its motion clock) chunk by chunk inside the pair loop, just
// before the first chunk of pairs that reads the grain, and the grains no pair reads after the
// loop. A chunk that read a block not yet written this step would see last step's polygon. So
// a pile of study hexagons with the grains stored in random order (a pair's partner anywhere in
// the arrays, so that the chunks' needs jump) and in placement order must follow exactly the
// same trajectory with the chunks as with every block written before the loop, through impacts,
// rebuilds and wall contacts, for the AVX2 kernels and the baseline ones.
#include "styles/pair/polygon_shadow.h"
#include "support/Scene.h"
#include "support/Trajectory.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <random>
#include <vector>

using namespace granula;

namespace {

struct Heap : test::Scene {
    Heap(bool chunked, bool wide, bool shuffled) {
        pair_style("polygon/shadow");
        pair("kn 1e5 mu 0.5 damping 0.3");
        box(-20, 20, 0, 40);
        const int shape = hexagon_shape(0.3);
        std::mt19937_64 rng(20261220);
        std::uniform_real_distribution<double> u(0.0, 1.0);
        std::vector<int> order(20 * 12);
        std::iota(order.begin(), order.end(), 0);
        if (shuffled) std::shuffle(order.begin(), order.end(), rng);
        for (int k : order) {
            const int row = k / 20, col = k % 20;
            grain(shape, {-19.0 + 2.0 * col + 0.1 * u(rng), 1.1 + 2.1 * row}, 0.8 + 0.2 * u(rng),
                  6.3 * u(rng), 1.0, {2.0 * (u(rng) - 0.5), -2.0 * u(rng)}, 4.0 * (u(rng) - 0.5));
        }
        integrator("verlet");
        gravity(1.0, 0.0, -1.0);
        dt(5e-4);
        poly().use_chunked_refresh(chunked);
        poly().use_wide_kernel(wide);
    }
    PolygonShadowPair& poly() { return dynamic_cast<PolygonShadowPair&>(*sim.pair); }
};

struct RefreshCase {
    bool wide, shuffled;
};

class ChunkedRefresh : public ::testing::TestWithParam<RefreshCase> {};

} // namespace

TEST_P(ChunkedRefresh, TrajectoryIsTheWholeRefreshOneBitForBit) {
    const RefreshCase rc = GetParam();
    if (rc.wide && !PolygonShadowPair::wide_kernel_available()) GTEST_SKIP() << "no AVX2";
    Heap chunked(true, rc.wide, rc.shuffled), whole(false, rc.wide, rc.shuffled);
    chunked.setup();
    whole.setup();
    std::size_t most_pairs = 0, most_contacts = 0;
    for (int block = 0; block < 30; ++block) {
        chunked.step(500);
        whole.step(500);
        most_pairs = std::max(most_pairs, chunked.sim.neighbors.pair_count());
        most_contacts = std::max(most_contacts, chunked.poly().register_path_pairs());
    }
    ASSERT_TRUE(test::same_trajectory(chunked.sim.grains, whole.sim.grains));
    // The scene did what the comparison needs: many chunks of pairs, contacts through the
    // register path, rebuilds, and the heap settled on the floor.
    EXPECT_GT(most_pairs, 6u * 64u);
    EXPECT_GT(most_contacts, 100u);
    EXPECT_GT(chunked.sim.neighbors.builds, 5);
    const Grains& a = chunked.sim.grains;
    double lowest = 1e300;
    for (std::size_t i = 0; i < a.count(); ++i) lowest = std::min(lowest, a.x[i].y);
    EXPECT_LT(lowest, 1.5);
}

INSTANTIATE_TEST_SUITE_P(Kernels, ChunkedRefresh,
                         ::testing::Values(RefreshCase{true, true}, RefreshCase{true, false},
                                           RefreshCase{false, true}),
                         [](const ::testing::TestParamInfo<RefreshCase>& param) {
                             return std::string(param.param.wide ? "avx2" : "baseline") +
                                    (param.param.shuffled ? "_shuffled" : "_placed");
                         });
