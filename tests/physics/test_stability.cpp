// Time-step stability (doc/model/physics-checks.md, section 2): a disc resting on the floor under
// gravity, nudged by a small amplitude, is a linear spring-dashpot (w = sqrt(kn / m), h = w dt) as
// long as it stays in contact. The thresholds where each integrator turns unstable are where theory
// puts them: central difference (verlet, leapfrog) h < 2 undamped and h < 2 (sqrt(1 + z^2) - z)
// with the damping seeing the lagged velocity; gear3 (4-value Gear) h < sqrt(2) undamped and
// h < 0.482 at z = 0.5. And every integrator is stable at the default-sized step
// 0.1 sqrt(m_min / kn) in a dense frictional, damped packing of clumps.
#include "support/Scene.h"

#include "grains/Random.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace granula::test {
namespace {

/// Largest |y - y_eq| / A over `steps` steps (stops early past 100 A). Unstable = past 50 A:
/// the growth saturates once the damped force reaches its clamp at zero (95 A for gear3 at
/// h = 0.5, zeta = 0.5), while stable runs stay below 1.1 A.
double growth(const std::string& integrator, double h, double zeta, int steps = 10000) {
    Scene s;
    s.box(-10, 10, 0, 10);
    s.walls_only({ylo});
    const double kn = 1e6, amplitude = 1e-5;
    s.pair("kn 1e6 mu 0 damping " + std::to_string(zeta));
    const double m = std::numbers::pi; // unit disc, unit density
    const double g = 0.01 * kn / m;    // equilibrium overlap 0.01 >> amplitude: always in contact
    const double y_eq = 1.0 - m * g / kn;
    const int a = s.disc({0.0, y_eq + amplitude}, 1.0);
    s.gravity(g, 0.0, -1.0);
    s.integrator(integrator);
    s.dt(h / std::sqrt(kn / m));
    s.setup();
    double worst = 0.0;
    for (int k = 0; k < steps && worst < 100.0; ++k) {
        s.step();
        worst = std::max(worst, std::abs(s.sim.grains.x[a].y - y_eq) / amplitude);
    }
    return worst;
}

TEST(Stability, CentralDifferenceUndampedThresholdIsTwo) {
    for (const char* integ : {"verlet", "leapfrog"}) {
        SCOPED_TRACE(integ);
        // Started at rest, Verlet's orbit is A cos(n phi), cos phi = 1 - h^2/2: never above A.
        EXPECT_LT(growth(integ, 1.95, 0.0), 1.0 + 1e-6);
        EXPECT_GT(growth(integ, 2.05, 0.0), 50.0);
    }
}

TEST(Stability, CentralDifferenceDampedThreshold) {
    const double zeta = 0.5, limit = 2.0 * (std::sqrt(1.0 + zeta * zeta) - zeta); // 1.236
    for (const char* integ : {"verlet", "leapfrog"}) {
        SCOPED_TRACE(integ);
        EXPECT_LT(growth(integ, 0.97 * limit, zeta), 1.0 + 1e-6);
        EXPECT_GT(growth(integ, 1.03 * limit, zeta), 50.0);
    }
}

TEST(Stability, Gear3Thresholds) {
    EXPECT_LT(growth("gear3", 0.97 * std::sqrt(2.0), 0.0), 1.1);
    EXPECT_GT(growth("gear3", 1.03 * std::sqrt(2.0), 0.0), 50.0);
    // Damping taken from the predicted velocity shrinks the region: 0.482 at zeta = 0.5.
    EXPECT_LT(growth("gear3", 0.46, 0.5), 1.1);
    EXPECT_GT(growth("gear3", 0.50, 0.5), 50.0);
}

TEST(Stability, EveryIntegratorIsStableAtATenthOfTheCriticalStep) {
    // 100 clumps (alpha 0.5, the most eccentric) and discs, friction 0.5 and damping 0.9 (the
    // hardest case for gear3), falling under gravity in a box: the run stays finite, overlaps
    // stay below the impact bound v sqrt(m / kn) / r_min = 4.4 sqrt(0.43 / 1e5) / 0.02 = 0.46
    // (v from a 1 m fall), and the total energy (kinetic + springs + gravity) never rises.
    for (const char* integ : {"verlet", "leapfrog", "gear3"}) {
        SCOPED_TRACE(integ);
        Scene s;
        s.box(0, 1, 0, 2);
        const double kn = 1e5, g = 9.81;
        s.pair("kn 1e5 mu 0.5 damping 0.9");
        const int trimer = s.sim.shapes.add_trimer("t", 0.5);
        std::mt19937_64 rng(3);
        for (int k = 0; k < 100; ++k) {
            const Vec2 x{0.05 + 0.1 * (k % 10), 0.05 + 0.1 * (k / 10)};
            const double size = 0.04 + 0.008 * uniform01(rng);
            const Vec2 v{uniform01(rng) - 0.5, uniform01(rng) - 0.5};
            if (k % 3)
                s.grain(trimer, x, size, 6.3 * uniform01(rng), 100.0, v);
            else
                s.disc(x, 0.8 * size, 100.0, v);
        }
        s.gravity(g, 0.0, -1.0);
        s.record_contacts();
        s.integrator(integ);
        s.dt(0.1 * std::sqrt(s.sim.min_grain_mass() / kn));
        s.setup();
        auto energy = [&] {
            double e = s.energy();
            for (std::size_t i = 0; i < s.sim.grains.count(); ++i)
                e += s.sim.grains.mass[i] * g * s.sim.grains.x[i].y;
            return e;
        };
        const double e0 = energy();
        double running_min = e0, rise = 0.0, worst_overlap = 0.0;
        for (int k = 0; k < 15000; ++k) {
            s.step();
            const double e = energy();
            rise = std::max(rise, e - running_min);
            running_min = std::min(running_min, e);
            worst_overlap = std::max(worst_overlap, s.sim.pair->max_relative_overlap());
        }
        EXPECT_TRUE(std::isfinite(energy()));
        EXPECT_LT(worst_overlap, 0.46);
        RecordProperty(std::string(integ) + "_rise_overlap",
                       std::to_string(rise / e0) + " " + std::to_string(worst_overlap));
        EXPECT_LT(rise, 1e-3 * e0);
        EXPECT_LT(s.sim.kinetic_energy(), 0.01 * e0) << "the pile must be settling";
    }
}

} // namespace
} // namespace granula::test
