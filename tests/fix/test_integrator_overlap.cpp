// Issue 29: two integrating fixes on the same grains advance them twice per step; the run refuses
// to start and names both fixes. Integrators on disjoint groups stay allowed.
#include "support/Deck.h"

#include <gtest/gtest.h>

#include <string>

namespace granula {
namespace {

using test::Deck;

const char* scene = "units si\n"
                    "region box block 0 0.02 0 0.02\n"
                    "create_box box\n"
                    "create_grains 10 shape disc radius 0.001 density 2600 seed 3\n"
                    "pair_style clump\n"
                    "pair_coeff * * kn 1e5 mu 0.5 damping 0.1\n"
                    "timestep 1e-5\n"
                    "thermo 0\n";

TEST(IntegratorOverlap, TwoIntegratorsOnAllIsAnErrorNamingBoth) {
    Deck d;
    d.run(std::string(scene) + "fix a all verlet\nfix b all leapfrog\n");
    const std::string e = d.error("run 10");
    EXPECT_NE(e.find("Fix a (verlet"), std::string::npos) << e;
    EXPECT_NE(e.find("fix b (leapfrog"), std::string::npos) << e;
    EXPECT_NE(e.find("both integrate grain"), std::string::npos) << e;
    EXPECT_EQ(d.sim().step, 0);
}

TEST(IntegratorOverlap, OverlappingGroupsAreAnError) {
    Deck d;
    d.run(std::string(scene) + "group low id 1:5\ngroup mid id 5:8\n"
                               "fix a low verlet\nfix b mid leapfrog\n");
    const std::string e = d.error("run 10");
    EXPECT_NE(e.find("both integrate grain 5"), std::string::npos) << e;
}

TEST(IntegratorOverlap, DisjointGroupsRun) {
    Deck d;
    d.run(std::string(scene) + "group low id 1:5\ngroup high id 6:10\n"
                               "fix a low verlet\nfix b high leapfrog\n");
    EXPECT_EQ(d.error("run 10"), "no error");
    EXPECT_EQ(d.sim().step, 10);
}

} // namespace
} // namespace granula
