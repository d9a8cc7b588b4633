// compute strain: engineering strains of the box since a reference the deck sets.
#include "support/Scene.h"

#include <gtest/gtest.h>

namespace granula::test {
namespace {

TEST(ComputeStrain, WallStrainsSinceTheReference) {
    Scene s;
    s.box(0, 2, 0, 4);
    s.sim.add_compute(
        ComputeRegistry::instance().get("strain", "compute style")(s.sim, "eps", "all", {}));
    Compute& c = *s.sim.find_compute("eps");
    EXPECT_EQ(c.vector(1), 0.0);
    // Height 4 -> 3.8 (compression 5%), width 2 -> 2.1 (extension 5%): eps_v = 0.
    s.sim.box.wall[yhi].position = 3.9;
    s.sim.box.wall[ylo].position = 0.1;
    s.sim.box.wall[xhi].position = 2.1;
    ++s.sim.serial;
    EXPECT_NEAR(c.vector(1), 0.05, 1e-14);
    EXPECT_NEAR(c.vector(2), -0.05, 1e-14);
    EXPECT_NEAR(c.vector(3), 0.0, 1e-14);
    EXPECT_NEAR(c.scalar(), 0.05, 1e-14);
    // A new reference: strains restart from the current box.
    c.modify({"reference"});
    EXPECT_EQ(c.vector(4), 3.8);
    s.sim.box.wall[yhi].position = 3.52; // height 3.42 = 0.9 * 3.8
    ++s.sim.serial;
    EXPECT_NEAR(c.vector(1), 0.1, 1e-14);
    EXPECT_NEAR(c.vector(2), 0.0, 1e-14);
    EXPECT_NEAR(c.vector(3), 0.1, 1e-14);
    EXPECT_THROW(c.modify({"bogus"}), InputError);
}

} // namespace
} // namespace granula::test
