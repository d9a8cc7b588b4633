// Normal impact of the linear spring-dashpot with the force clamped at zero
// (doc/model/physics-checks.md, section 1; Schwager & Poeschel 2007): restitution e and contact
// duration t_c against the closed forms, for disc-disc (unequal masses: checks m_eff) and disc-wall
// impacts, every integrator.
#include "support/Scene.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace granula::test {
namespace {

struct Impact {
    double e, tc_omega0;
};

/// Closed forms for f_n = max(0, kn h + cn dh/dt), omega0 = sqrt(kn / m_eff).
Impact closed_form(double zeta) {
    if (zeta < 1.0) {
        const double w = std::sqrt(1.0 - zeta * zeta);
        const double tc = (std::numbers::pi - 2.0 * std::asin(zeta)) / w;
        return {std::exp(-zeta * tc), tc};
    }
    if (zeta == 1.0) return {std::exp(-2.0), 2.0};
    const double om = std::sqrt(zeta * zeta - 1.0);
    const double tc = std::log((zeta + om) / (zeta - om)) / om;
    return {std::exp(-zeta * tc), tc};
}

TEST(ClosedForm, RestitutionTableOfPhysicsChecks) {
    // The values of doc/model/physics-checks.md, section 1, an independent check of the formulas
    // above.
    EXPECT_NEAR(closed_form(0.1).e, 0.74408, 2e-5);
    EXPECT_NEAR(closed_form(0.1).tc_omega0, 2.95608, 2e-5);
    EXPECT_NEAR(closed_form(0.5).e, 0.29844, 2e-5);
    EXPECT_NEAR(closed_form(0.5).tc_omega0, 2.41840, 2e-5);
    EXPECT_NEAR(closed_form(0.9).e, 0.15528, 2e-5);
    EXPECT_NEAR(closed_form(1.5).e, 0.07559, 2e-5);
    EXPECT_NEAR(closed_form(1.5).tc_omega0, 1.72164, 2e-5);
    EXPECT_NEAR(closed_form(0.0).tc_omega0, std::numbers::pi, 1e-12);
}

struct Measured {
    double e, tc_omega0;
};

/// One head-on impact at h = omega0 dt; `wall`: disc on the floor, else two unequal discs.
Measured impact(const std::string& integrator, double zeta, bool wall, double h,
                double onset = 0.0) {
    Scene s;
    const double kn = 1e6, v0 = 1.0;
    s.box(-10, 10, -10, 10);
    s.walls_only(wall ? std::initializer_list<int>{ylo} : std::initializer_list<int>{});
    s.pair("kn 1e6 mu 0 damping " + std::to_string(zeta));
    int a = 0, b = -1;
    double meff;
    if (wall) {
        // `onset` (a fraction of one step's travel) shifts where the first contact step falls.
        const double travel = v0 * h / std::sqrt(kn / (std::numbers::pi * 1.0));
        a = s.disc({0.0, -10.0 + 1.0 + 1e-4 + onset * travel}, 1.0, 1.0, {0.0, -v0});
        meff = s.sim.grains.mass[a];
    } else {
        a = s.disc({-1.0 - 1e-4, 0.0}, 1.0, 1.0, {0.6 * v0, 0.0});
        b = s.disc({0.7, 0.0}, 0.7, 1.0, {-0.4 * v0, 0.0});
        const double ma = s.sim.grains.mass[a], mb = s.sim.grains.mass[b];
        meff = ma * mb / (ma + mb);
    }
    const double omega0 = std::sqrt(kn / meff);
    const double dt = h / omega0;
    s.integrator(integrator);
    s.dt(dt);
    s.setup();
    auto vrel = [&] {
        const Grains& g = s.sim.grains;
        return wall ? -g.v[a].y : g.v[a].x - g.v[b].x; // approach speed
    };
    const double before = vrel();
    long long contact_steps = 0, free_steps = 0;
    bool touched = false;
    const long long limit = static_cast<long long>(20.0 / h);
    for (long long k = 0; k < limit; ++k) {
        s.step();
        const bool force = s.sim.grains.f[a].x != 0.0 || s.sim.grains.f[a].y != 0.0;
        if (force) {
            ++contact_steps;
            touched = true;
        } else if (touched && ++free_steps > 50) {
            break; // a few free steps (Gear's higher derivatives settle in two)
        }
    }
    return {-vrel() / before, static_cast<double>(contact_steps) * dt * omega0};
}

class NormalImpact : public ::testing::TestWithParam<std::string> {};

TEST_P(NormalImpact, RestitutionAndDurationWithin1Percent) {
    const std::string integrator = GetParam();
    const double zetas[] = {0.0, 0.1, 0.3, 0.5, 0.7, 0.9, 1.0, 1.5};
    for (bool wall : {true, false})
        for (double zeta : zetas) {
            const Impact exact = closed_form(zeta);
            const Measured m = impact(integrator, zeta, wall, 0.002);
            SCOPED_TRACE(integrator + (wall ? " disc-wall" : " disc-disc") +
                         " zeta=" + std::to_string(zeta));
            EXPECT_NEAR(m.e, exact.e, 0.01 * exact.e);
            EXPECT_NEAR(m.tc_omega0, exact.tc_omega0, 0.01 * exact.tc_omega0);
            // Far tighter than the 1% asked, at this step: documents the measured accuracy.
            EXPECT_NEAR(m.e, exact.e, 2e-3 * exact.e + 1e-4);
        }
}

INSTANTIATE_TEST_SUITE_P(Integrators, NormalImpact,
                         ::testing::Values("verlet", "leapfrog", "gear3"));

TEST(NormalImpact, VerletRestitutionErrorIsFirstOrderWithDamping) {
    // Damping sees the half-step velocity: |e - e_exact| ~ C h (doc/model/physics-checks.md,
    // section 1). The onset phase adds an error that oscillates with h; averaging over phases
    // leaves the systematic part, whose order is the integrator's.
    const double exact = closed_form(0.3).e;
    auto error = [&](double h) {
        double sum = 0.0;
        const int phases = 16;
        for (int k = 0; k < phases; ++k)
            sum += impact("verlet", 0.3, true, h, (k + 0.5) / phases).e - exact;
        return std::abs(sum / phases);
    };
    const double e1 = error(0.04), e2 = error(0.02), e3 = error(0.01);
    RecordProperty("errors",
                   std::to_string(e1) + " " + std::to_string(e2) + " " + std::to_string(e3));
    EXPECT_GT(e1, 0.0);
    const double order = std::log2(e1 / e3) / 2.0;
    EXPECT_GT(order, 0.6);
    EXPECT_LT(order, 1.6);
    EXPECT_LT(e2, e1);
}

} // namespace
} // namespace granula::test
