// fix damping against the analytic decays:
// - Cundall local damping on a linear oscillator (a disc squeezed between two walls, total
//   stiffness 2 k_n, no contact damping): the force is (1 - A) k x while the grain speeds up and
//   (1 + A) k x while it slows down, so energy balance over each half-cycle gives successive
//   turning amplitudes X_{n+1} = X_n sqrt((1 - A) / (1 + A)), independent of the period.
// - Global viscous damping of a free disc: v(t) = v0 exp(-G t), omega(t) = omega0 exp(-G t).
#include "tests/support/Scene.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

namespace granula::test {
namespace {

/// Turning amplitudes |x - 1| of the squeezed disc, starting at rest at x = 1 + x0.
std::vector<double> turning_amplitudes(const std::string& damping_args, double x0, int count) {
    Scene s;
    s.box(0, 2, -5, 5);
    s.walls_only({xlo, xhi});
    s.pair("kn 1e6 mu 0 damping 0");
    const int g = s.disc({1.0 + x0, 0.0}, 1.01); // overlap 0.01 with each wall at rest
    s.integrator("verlet");
    if (!damping_args.empty()) s.fix("damp", "all", "damping", damping_args);
    const double m = s.sim.grains.mass[g];
    const double period = 2.0 * std::numbers::pi * std::sqrt(m / (2.0 * 1e6));
    s.dt(period / 4000.0);
    s.setup();
    std::vector<double> amplitudes{x0};
    double v_before = 0.0;
    for (long long k = 0; k < 40000 && static_cast<int>(amplitudes.size()) <= count; ++k) {
        s.step();
        const double v = s.sim.grains.v[g].x;
        if (k > 0 && v * v_before < 0.0) amplitudes.push_back(std::abs(s.sim.grains.x[g].x - 1.0));
        v_before = v;
    }
    return amplitudes;
}

TEST(FixDamping, LocalDampingShrinksEachHalfCycleBySqrtOneMinusAOverOnePlusA) {
    const double a = 0.2, x0 = 0.005;
    const double q = std::sqrt((1.0 - a) / (1.0 + a));
    const auto amp = turning_amplitudes("local 0.2", x0, 5);
    ASSERT_EQ(amp.size(), 6u);
    for (std::size_t n = 1; n < amp.size(); ++n)
        EXPECT_NEAR(amp[n] / amp[n - 1], q, 2e-3 * q) << "half-cycle " << n;
    EXPECT_NEAR(amp[5], x0 * std::pow(q, 5), 5e-3 * x0 * std::pow(q, 5));
}

TEST(FixDamping, WithoutDampingTheOscillatorKeepsItsAmplitude) {
    // The control: the same oscillator undamped keeps X0, so the decay above is the fix's.
    const auto amp = turning_amplitudes("", 0.005, 4);
    ASSERT_EQ(amp.size(), 5u);
    for (double x : amp) EXPECT_NEAR(x, 0.005, 1e-5);
}

TEST(FixDamping, GlobalViscousDampingDecaysAsExpMinusGT) {
    Scene s;
    s.box(-100, 100, -100, 100);
    s.pair("kn 1e6 mu 0.5 damping 0.1");
    const int g = s.disc({0, 0}, 1.0, 1.0, {1.0, 0.5}, 2.0);
    s.integrator("verlet");
    s.fix("damp", "all", "damping", "viscous 3");
    s.dt(2e-5);
    s.setup();
    s.step(25000); // t = 0.5 s, G t = 1.5
    const double decay = std::exp(-3.0 * 0.5);
    EXPECT_NEAR(s.sim.grains.v[g].x, 1.0 * decay, 1e-3 * decay);
    EXPECT_NEAR(s.sim.grains.v[g].y, 0.5 * decay, 0.5e-3 * decay);
    EXPECT_NEAR(s.sim.grains.omega[g], 2.0 * decay, 2e-3 * decay);
}

TEST(FixDamping, GroupMembersOnlyAreDamped) {
    Scene s;
    s.box(-100, 100, -100, 100);
    s.pair("kn 1e6 mu 0.5 damping 0.1");
    const int a = s.disc({-10, 0}, 1.0, 1.0, {1.0, 0.0});
    const int b = s.disc({10, 0}, 1.0, 1.0, {1.0, 0.0});
    s.group("slow", {a});
    s.integrator("verlet");
    s.fix("damp", "slow", "damping", "viscous 3");
    s.dt(2e-5);
    s.setup();
    s.step(25000);
    EXPECT_NEAR(s.sim.grains.v[a].x, std::exp(-1.5), 1e-3);
    EXPECT_DOUBLE_EQ(s.sim.grains.v[b].x, 1.0);
}

TEST(FixDamping, BadInputNamesTheWord) {
    Scene s;
    s.box(0, 1, 0, 1);
    auto message = [&](const std::string& args) {
        try {
            s.fix("d", "all", "damping", args);
        } catch (const std::exception& e) {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    EXPECT_NE(message("local 1.5").find("1.5"), std::string::npos);
    EXPECT_NE(message("viscous -1").find("-1"), std::string::npos);
    EXPECT_NE(message("locale 0.5").find("locale"), std::string::npos);
    EXPECT_NE(message("local").find("damping"), std::string::npos);
}

} // namespace
} // namespace granula::test
