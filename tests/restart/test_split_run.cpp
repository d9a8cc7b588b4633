// Issue 29: `run N; run N` continues exactly as `run 2N` when the deck changes nothing between the
// runs (as read_restart + run does); a change in between still recomputes the forces.
#include "support/Deck.h"

#include <gtest/gtest.h>

#include <cstring>
#include <string>

namespace granula {
namespace {

using test::Deck;

const char* scene = "units si\n"
                    "region box block 0 0.02 0 0.02\n"
                    "create_box box\n"
                    "create_grains 40 shape clump alpha 0.3 radius 0.001 area_ratio 2 "
                    "density 2600 seed 7\n"
                    "pair_style clump\n"
                    "pair_coeff * * kn 1e5 mu 0.5 damping 0.1\n"
                    "timestep 2e-5\n"
                    "fix move all verlet\n"
                    "fix down all gravity 9.81 vector 0 -1\n"
                    "thermo 0\n";

bool same_bits(const Grains& a, const Grains& b) {
    const auto eq = [](const auto& u, const auto& v) {
        return u.size() == v.size() &&
               std::memcmp(u.data(), v.data(), u.size() * sizeof(u[0])) == 0;
    };
    return eq(a.x, b.x) && eq(a.v, b.v) && eq(a.theta, b.theta) && eq(a.omega, b.omega) &&
           eq(a.f, b.f);
}

TEST(SplitRun, TwoRunsEqualOneRunBitForBit) {
    Deck whole, split;
    whole.run(std::string(scene) + "run 3000\n");
    split.run(std::string(scene) + "run 1500\nrun 1500\n");
    ASSERT_EQ(split.sim().step, 3000);
    EXPECT_TRUE(same_bits(whole.sim().grains, split.sim().grains));
    Deck thirds;
    thirds.run(std::string(scene) + "run 1000\nthermo 100\nrun 1000\nrun 1000 post no\n");
    EXPECT_TRUE(same_bits(whole.sim().grains, thirds.sim().grains)); // output is no change
}

TEST(SplitRun, ChangeBetweenRunsRecomputesTheForces) {
    Deck kept, changed;
    kept.run(std::string(scene) + "run 1500\n");
    changed.run(std::string(scene) + "run 1500\nvelocity all set 0 0\nrun 0\n");
    // the contacts' damping sees the new velocities: the setup forces are recomputed
    const auto& f0 = kept.sim().grains.f;
    const auto& f1 = changed.sim().grains.f;
    ASSERT_EQ(f0.size(), f1.size());
    EXPECT_NE(std::memcmp(f0.data(), f1.data(), f0.size() * sizeof(f0[0])), 0);
}

} // namespace
} // namespace granula
