// fix biaxial on a sample servoed to sigma3: the top and bottom walls close at the prescribed
// strain rate (eps1 = EDOT t, with EDOT from the inertial number I = EDOT sqrt(<m>/sigma3)), the
// lateral stress stays within 1% of sigma3, and the exposed strains and stresses are those of the
// walls.
#include "tests/fix/ProtocolDeck.h"

#include <gtest/gtest.h>

#include <vector>

namespace granula::test {
namespace {

/// A clump sample servoed isotropically to `sigma3` and held until it is static.
void prepared_sample(ProtocolDeck& d, double sigma3) {
    d.loose_sample(150, "clump alpha 0.3", 1e6, 0.3);
    d.run("pair_coeff * wall mu 0");
    d.run(fmt::format("fix servo all servo/wall xlo xhi ylo yhi stress {:.17g}", sigma3));
    d.run("run 0");
    Simulation& sim = d.sim();
    long long k = 0;
    for (; k < 1000000 && d.worst_wall_error(sigma3) >= 0.01; ++k) sim.step_once();
    ASSERT_LT(d.worst_wall_error(sigma3), 0.01) << "isotropic compression did not converge";
    for (int j = 0; j < 5000; ++j) sim.step_once();
    d.run("unfix servo");
}

// The prepared sample (frictionless walls, see test_servo_wall.cpp) is loaded at the study's
// inertial number 5e-5 to eps1 = 1%. Without the lateral walls' integral term sigma3 strays 1.06%
// (the proportional law's lag while the walls move out with the dilation).
TEST(FixBiaxial, StrainGrowsAtTheInertialRateWhileSigma3IsHeld) {
    ProtocolDeck d;
    const double sigma3 = 1e3, inertial = 5e-5; // the study's inertial number
    prepared_sample(d, sigma3);
    Simulation& sim = d.sim();
    double mean_mass = 0.0;
    for (double m : sim.grains.mass) mean_mass += m;
    mean_mass /= static_cast<double>(sim.grains.count());
    const double edot = inertial / std::sqrt(mean_mass / sigma3);
    const double h0 = sim.box.height(), w0 = sim.box.width();

    d.run(fmt::format("fix load all biaxial inertial {:.17g} sigma3 {:.17g}", inertial, sigma3));
    d.run("run 0");
    const long long first = sim.step;
    // sigma3 as a user reads it: its mean over the last 1000 steps (moving window, as in
    // test_servo_wall.cpp), checked at every step once the window is full.
    double worst_sigma3 = 0.0, worst_instant = 0.0;
    constexpr int window = 1000;
    std::vector<double> ring(window);
    double sum = 0.0;
    const long long steps = static_cast<long long>(0.01 / (edot * sim.dt)) + 1; // to eps1 = 1%
    for (long long k = 0; k < steps; ++k) {
        sim.step_once();
        const double s3 = d.value("f_load[5]");
        double& slot = ring[static_cast<std::size_t>(k % window)];
        if (k >= window) sum -= slot;
        slot = s3;
        sum += s3;
        worst_instant = std::max(worst_instant, std::abs(s3 - sigma3) / sigma3);
        if (k + 1 >= window)
            worst_sigma3 = std::max(worst_sigma3, std::abs(sum / window - sigma3) / sigma3);
    }
    const double t = static_cast<double>(sim.step - first) * sim.dt;
    const double eps1 = d.value("f_load[1]");
    EXPECT_NEAR(eps1, edot * t, 1e-3 * edot * t); // the rate to 0.1%
    EXPECT_GT(eps1, 0.0099);
    EXPECT_LT(worst_sigma3, 0.01);
    // The exposed values are the walls'.
    const Box& b = sim.box;
    EXPECT_NEAR(eps1, (h0 - b.height()) / h0, 1e-12);
    EXPECT_NEAR(d.value("f_load[2]"), (w0 - b.width()) / w0, 1e-12);
    EXPECT_NEAR(d.value("f_load[3]"), d.value("f_load[1]") + d.value("f_load[2]"), 1e-12);
    EXPECT_NEAR(d.value("f_load[4]"), 0.5 * (b.stress(ylo) + b.stress(yhi)), 1e-9);
    EXPECT_DOUBLE_EQ(d.value("f_load"), eps1);
    // Under compression the vertical stress exceeds the lateral one.
    EXPECT_GT(d.value("f_load[4]"), 1.2 * sigma3);
    std::printf("  eps1 %.5f eps3 %.5f sigma1/sigma3 %.3f worst sigma3 error %.3g (window mean), "
                "%.3g (instantaneous), %lld steps\n",
                eps1, d.value("f_load[2]"), d.value("f_load[4]") / sigma3, worst_sigma3,
                worst_instant, steps);
}

TEST(FixBiaxial, BadInputNamesTheWord) {
    ProtocolDeck d;
    d.loose_sample(10, "disc", 1e6, 0.0, 0.3, 0.3);
    EXPECT_NE(d.error("fix b all biaxial speed 1 sigma3 10").find("speed"), std::string::npos);
    EXPECT_NE(d.error("fix b all biaxial rate 1 sigma 10").find("sigma"), std::string::npos);
    EXPECT_NE(d.error("fix b all biaxial inertial -1 sigma3 10").find("inertial"),
              std::string::npos);
    EXPECT_NE(d.error("fix b all biaxial rate 1 sigma3 10 gain 3").find("gain"), std::string::npos);
}

} // namespace
} // namespace granula::test
