// The study's protocol decks (inputs/study: placement, expansion, isotropic compression) run whole
// on 300 dense clumps (alpha 0.3) end with the packing in static equilibrium:
// - kinetic energy per grain below 1e-6 sigma0 <d> (doc/model/physics-checks.md, section 7: 1e-8 to
// 1e-6 at
//   equilibrium); isotropic.in stops at 1e-4 sigma0^2 A / k_n, about 1e-7 sigma0 <d> per grain;
// - unbalanced force: the mean over the force-bearing grains of |sum of the forces on the grain|
//   below 1e-2 of the mean contact force. A grain vibrating with kinetic energy e at the contact
//   frequency sqrt(k_n / m) carries a net force of about sqrt(2 e k_n); at e = 1e-6 sigma0 <d>
//   and kappa = 1000 that is 0.045 sigma0 <d>, with a mean contact force of about sigma0 <d> / 2:
//   1e-2 asks five times less than what the energy bound alone allows.
// - the wall stresses equal the Love-Weber stress of the contact forces inside within 1%
//   (doc/model/physics-checks.md, section 7): both are the same tensor only when every grain is
//   balanced.
// Runs in a few seconds (about 170,000 steps of 300 grains).
#include "styles/compute/coordination.h"
#include "tests/fix/ProtocolDeck.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace granula::test {
namespace {

TEST(ProtocolEquilibrium, IsotropicStateOfTheStudyDecksIsStatic) {
    ProtocolDeck d;
    const std::string study = std::string(GRANULA_SOURCE_DIR) + "/inputs/study";
    for (const char* line :
         {"variable shape index clump", "variable alpha index 0.3", "variable state index dense",
          "variable seed index 3", "variable N index 300", "variable thermo_every index 1000000",
          "variable tag string protocol_test"})
        d.run(line);
    d.run("variable study index " + study);
    d.run("include " + study + "/params.in");
    d.run("include " + study + "/prepare.in");
    d.run("include " + study + "/isotropic.in");
    // The walls stand still now (isotropic.in removed the servo): recompute the forces of this
    // state with the contact table recorded.
    d.run("compute sig all stress");
    d.run("compute backbone all coordination walls yes");
    d.run("run 0");
    Simulation& sim = d.sim();
    const Grains& g = sim.grains;
    const double sigma0 = d.value("v_sigma0");
    ASSERT_EQ(g.count(), 300u);

    double mean_d = 0.0, ke = 0.0;
    for (std::size_t i = 0; i < g.count(); ++i) {
        mean_d += 2.0 * g.size[i] * sim.shapes[g.shape[i]].bounding_radius;
        ke += 0.5 * g.mass[i] * norm2(g.v[i]) + 0.5 * g.inertia[i] * g.omega[i] * g.omega[i];
    }
    mean_d /= static_cast<double>(g.count());
    const double ke_per_grain = ke / static_cast<double>(g.count()) / (sigma0 * mean_d);
    EXPECT_LT(ke_per_grain, 1e-6);

    auto* z = dynamic_cast<CoordinationCompute*>(sim.find_compute("backbone"));
    ASSERT_NE(z, nullptr);
    const std::vector<std::uint8_t>& rattler = z->rattler_flags();
    double unbalanced = 0.0;
    int bearing = 0;
    for (std::size_t i = 0; i < g.count(); ++i) {
        if (rattler[i]) continue;
        unbalanced += std::sqrt(norm2(g.f[i]));
        ++bearing;
    }
    ASSERT_GT(bearing, 200);
    unbalanced /= bearing;
    double contact_force = 0.0;
    int points = 0;
    for (const ContactPoint& c : sim.contacts.points) {
        if (c.fn <= 0.0) continue;
        contact_force += c.fn;
        ++points;
    }
    ASSERT_GT(points, 0);
    contact_force /= points;
    EXPECT_LT(unbalanced / contact_force, 1e-2);

    const double wall_xx = d.value("c_sig[7]"), wall_yy = d.value("c_sig[8]");
    const double lw_xx = d.value("c_sig[11]"), lw_yy = d.value("c_sig[12]");
    EXPECT_NEAR(lw_xx / wall_xx, 1.0, 0.01);
    EXPECT_NEAR(lw_yy / wall_yy, 1.0, 0.01);
    // The isotropic step's own criterion: every wall within 1% of sigma0.
    for (int s = 0; s < 4; ++s) EXPECT_NEAR(sim.box.stress(s) / sigma0, 1.0, 0.01);
    std::printf("  300 clumps, isotropic state at step %lld: ke per grain %.3g sigma0 <d>, "
                "unbalanced force %.3g of the mean contact force %.4g N/m (%d bearing grains), "
                "Love-Weber / wall xx %.5f yy %.5f, z* %.4f\n",
                sim.step, ke_per_grain, unbalanced / contact_force, contact_force, bearing,
                lw_xx / wall_xx, lw_yy / wall_yy, d.value("c_backbone"));
}

} // namespace
} // namespace granula::test
