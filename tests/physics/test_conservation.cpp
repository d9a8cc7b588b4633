// Conservation laws of the engine, per integrator (doc/model/physics-checks.md, section 3):
//  - an undamped frictionless collision conserves energy to the integrator's bound: velocity
//    Verlet's energy error during contact is the shadow-energy gap (h^2/4) E_elastic, h = w0 dt;
//  - the convergence order in dt on a smooth spring problem (a disc held between two walls):
//    verlet and leapfrog 2, gear3 3;
//  - grain-grain collisions (clumps, friction, damping) conserve linear momentum exactly and
//    angular momentum exactly for the central-difference schemes;
//  - a closed box without damping or friction: momentum bounded by the walls, energy bounded;
//    with friction and damping: energy never increases beyond the integrator's shadow gap.
#include "support/Scene.h"

#include "grains/Random.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace granula::test {
namespace {

constexpr double pi = std::numbers::pi;

double angular_momentum(const Simulation& sim) {
    const Grains& g = sim.grains;
    double L = 0.0;
    for (std::size_t i = 0; i < g.count(); ++i)
        L += g.mass[i] * cross(g.x[i], g.v[i]) + g.inertia[i] * g.omega[i];
    return L;
}

/// Max relative energy error over an undamped frictionless head-on disc-disc collision at
/// h = w0 dt, and the error left after it. `phase` in [0, 1) sets where the contact onset falls
/// inside a step; `spring_share` returns the share of the energy in the relative motion.
struct EnergyError {
    double during, after, spring_share;
};
EnergyError disc_collision(const std::string& integrator, double h, double phase = 0.37) {
    Scene s;
    s.box(-20, 20, -20, 20, false);
    s.pair("kn 1e6 mu 0 damping 0");
    const double ma = std::numbers::pi, mb = std::numbers::pi * 0.49;
    const double w0 = std::sqrt(1e6 * (ma + mb) / (ma * mb));
    const double gap = (3.0 + phase) * 1.0 * h / w0; // closing speed 1
    const int a = s.disc({-1.0 - gap, 0.0}, 1.0, 1.0, {0.6, 0.0});
    s.disc({0.7, 0.0}, 0.7, 1.0, {-0.4, 0.0});
    s.record_contacts();
    s.integrator(integrator);
    s.dt(h / w0);
    s.setup();
    const double e0 = s.energy();
    double worst = 0.0;
    const long long steps = static_cast<long long>(2.0 * pi / h) + 200;
    for (long long k = 0; k < steps; ++k) {
        s.step();
        worst = std::max(worst, std::abs(s.energy() - e0) / e0);
    }
    EXPECT_TRUE(s.sim.contacts.points.empty()) << "the discs must have separated";
    EXPECT_LT(s.sim.grains.v[a].x, 0.0); // they bounced
    const double relative = 0.5 * ma * mb / (ma + mb) * 1.0 * 1.0;
    return {worst, std::abs(s.energy() - e0) / e0, relative / e0};
}

TEST(EnergyConservation, VerletCollisionErrorIsTheShadowEnergyGap) {
    // Verlet conserves I = v^2 + w^2 x^2 (1 - h^2/4) exactly on a linear spring (relative motion),
    // so E = v^2 + w^2 x^2 swings between I and I / (1 - h^2/4). Entering contact at a fraction s
    // of a step sets I = E0 (1 - s (1 - s) h^2): the error at maximum compression is
    // (h^2/4) (1 - 4 s (1 - s)) of the relative-motion energy, at most h^2/4 (s -> 0 or 1), 0 at
    // s = 1/2. Over 16 onset phases the worst must reach the bound (s = 1/32: 0.88 of it) and
    // none exceed it: second order, and not smaller (a first-order scheme or a wrong force
    // would break one side).
    for (double h : {0.2, 0.1, 0.05}) {
        double worst_ratio = 0.0, worst_after = 0.0;
        for (int k = 0; k < 16; ++k) {
            const EnergyError e = disc_collision("verlet", h, (k + 0.5) / 16.0);
            const double bound = e.spring_share * h * h / 4.0;
            worst_ratio = std::max(worst_ratio, e.during / bound);
            worst_after = std::max(worst_after, e.after / bound);
        }
        SCOPED_TRACE("h = " + std::to_string(h));
        RecordProperty("verlet_gap_ratio_h" + std::to_string(h), std::to_string(worst_ratio));
        RecordProperty("verlet_after_ratio_h" + std::to_string(h), std::to_string(worst_after));
        EXPECT_GT(worst_ratio, 0.8);
        EXPECT_LT(worst_ratio, 1.02);
        EXPECT_LT(worst_after, 1.0);
    }
}

TEST(EnergyConservation, CollisionEnergyErrorShrinksWithTheStep) {
    // Leap-frog reports half-step velocities, so its energy is compared after the contact, where
    // the velocities are constant; gear3's during and after. The contact onset is a kink, so the
    // post-collision error is at least first order in h for every scheme
    // (doc/model/physics-checks.md).
    for (const char* integ : {"verlet", "leapfrog", "gear3"}) {
        SCOPED_TRACE(integ);
        const EnergyError e1 = disc_collision(integ, 0.2), e2 = disc_collision(integ, 0.05);
        RecordProperty(std::string(integ) + "_disc_after_h0.2_h0.05",
                       std::to_string(e1.after) + " " + std::to_string(e2.after));
        RecordProperty(std::string(integ) + "_disc_during_h0.2_h0.05",
                       std::to_string(e1.during) + " " + std::to_string(e2.during));
        EXPECT_LT(e1.after, 0.01);
        EXPECT_LT(e2.after, e1.after / 4.0 + 1e-12);
        if (std::string(integ) == "gear3") {
            EXPECT_LT(e1.during, 0.02);
            EXPECT_LT(e2.during, e1.during / 4.0);
        }
    }
}

TEST(EnergyConservation, ClumpCollisionUndampedFrictionless) {
    // Two trimers meet off-centre: members touch in turn, the clumps spin up. Energy (translation
    // + rotation + springs) comes back to its initial value as the step shrinks.
    auto run = [](const std::string& integrator, double h) {
        Scene s;
        s.box(-20, 20, -20, 20, false);
        s.pair("kn 1e6 mu 0 damping 0");
        const int shape = s.sim.shapes.add_trimer("t", 0.4);
        s.grain(shape, {-1.05, 0.3}, 1.0, 0.2, 1.0, {1.0, 0.0});
        s.grain(shape, {1.05, -0.2}, 1.0, 1.3, 1.0, {-1.0, 0.0}, 0.5);
        const double m = s.sim.grains.mass[0];
        const double dt = h / std::sqrt(1e6 / (0.5 * m));
        s.record_contacts();
        s.integrator(integrator);
        s.dt(dt);
        s.setup();
        const double e0 = s.energy();
        double worst = 0.0, spin = 0.0;
        bool touched = false;
        for (double t = 0; t < 1.5; t += dt) {
            s.step();
            touched = touched || !s.sim.contacts.points.empty();
            worst = std::max(worst, std::abs(s.energy() - e0) / e0);
        }
        spin = std::abs(s.sim.grains.omega[0]);
        EXPECT_TRUE(touched);
        EXPECT_TRUE(s.sim.contacts.points.empty()) << "the clumps must have separated";
        EXPECT_GT(spin, 0.05) << "an off-centre hit must spin the clumps";
        return std::pair{worst, std::abs(s.energy() - e0) / e0};
    };
    for (const char* integ : {"verlet", "gear3"}) {
        SCOPED_TRACE(integ);
        const auto [during1, after1] = run(integ, 0.1);
        const auto [during2, after2] = run(integ, 0.05);
        RecordProperty(std::string(integ) + "_clump_during_after_h0.1_h0.05",
                       std::to_string(during1) + " " + std::to_string(after1) + " " +
                           std::to_string(during2) + " " + std::to_string(after2));
        EXPECT_LT(during1, 0.01);
        EXPECT_LT(after1, 2e-3);
        EXPECT_LT(during2, during1 / 2.5);
        EXPECT_LT(after2, after1 / 2.0 + 1e-12);
    }
}

/// A disc held between two walls, both overlapping it by h0: a linear spring of stiffness 2 kn
/// about the centre as long as the amplitude stays below h0. Started at rest at x = A; returns
/// the phase-space error hypot(x - A cos wt, (v - v_exact) / w) / A after `periods` periods
/// (leap-frog's velocity is compared at t + dt/2, where it lives), and x(T) through `position`.
double spring_error(const std::string& integrator, double h, double periods = 4.25,
                    double* position = nullptr, long long* steps_done = nullptr) {
    Scene s;
    const double h0 = 0.01, amplitude = 0.002, kn = 1e6;
    s.box(-1.0 + h0, 1.0 - h0, -10, 10);
    s.walls_only({xlo, xhi});
    s.pair("kn 1e6 mu 0 damping 0");
    const int a = s.disc({amplitude, 0.0}, 1.0);
    const double w = std::sqrt(2.0 * kn / s.sim.grains.mass[a]);
    s.integrator(integrator);
    s.dt(h / w);
    s.setup();
    const long long steps = std::llround(periods * 2.0 * pi / h);
    s.step(steps);
    const double t = s.sim.time;
    const double tv = integrator == "leapfrog" ? t + 0.5 * h / w : t;
    const double x = s.sim.grains.x[a].x, v = s.sim.grains.v[a].x;
    if (position) *position = x / amplitude;
    if (steps_done) *steps_done = steps;
    return std::hypot(x - amplitude * std::cos(w * t), (v + amplitude * w * std::sin(w * tv)) / w) /
           amplitude;
}

TEST(ConvergenceOrder, SmoothSpringProblem) {
    // Expected orders: 2 for the central-difference schemes; the 4-value Gear ("third order",
    // Taylor terms to da/dt) converges at order 4 on a linear spring: an independent 20-line
    // re-implementation of the scheme gives log2 ratios 4.0005 and 4.0003 at h = 0.1, 0.05, 0.025
    // over the same 4.25 periods (doc/validation/engine.md). At least its nominal 3 is required.
    struct Expect {
        const char* integrator;
        double lo, hi;
    };
    for (const Expect& e :
         {Expect{"verlet", 1.9, 2.1}, Expect{"leapfrog", 1.9, 2.1}, Expect{"gear3", 3.0, 4.3}}) {
        const double e1 = spring_error(e.integrator, 0.1), e2 = spring_error(e.integrator, 0.05),
                     e3 = spring_error(e.integrator, 0.025);
        const double order1 = std::log2(e1 / e2), order2 = std::log2(e2 / e3);
        RecordProperty(std::string(e.integrator) + "_errors",
                       std::to_string(e1) + " " + std::to_string(e2) + " " + std::to_string(e3));
        SCOPED_TRACE(std::string(e.integrator) + " errors " + std::to_string(e1) + " " +
                     std::to_string(e2) + " " + std::to_string(e3));
        EXPECT_GT(order1, e.lo);
        EXPECT_LT(order1, e.hi);
        EXPECT_GT(order2, e.lo);
        EXPECT_LT(order2, e.hi);
    }
}

TEST(ConvergenceOrder, VerletMatchesItsExactDiscreteSolution) {
    // Started at rest, Verlet's recurrence x_{n+1} = (2 - h^2) x_n - x_{n-1} with
    // x_1 = (1 - h^2/2) x_0 has the exact solution x_n = A cos(n phi), phi = 2 asin(h/2).
    // Leap-frog has the same positions.
    for (const char* integ : {"verlet", "leapfrog"}) {
        const double h = 0.1;
        double x = 0.0;
        long long steps = 0;
        spring_error(integ, h, 4.25, &x, &steps);
        const double n = static_cast<double>(steps);
        EXPECT_NEAR(x, std::cos(n * 2.0 * std::asin(h / 2.0)), 1e-8) << integ;
        EXPECT_GT(std::abs(x - std::cos(n * h)), 0.005) << "the phase error must be visible";
    }
}

TEST(MomentumConservation, ClumpCollisionsWithFrictionAndDamping) {
    for (const char* integ : {"verlet", "leapfrog", "gear3"}) {
        SCOPED_TRACE(integ);
        Scene s;
        s.box(-20, 20, -20, 20, false);
        s.pair("kn 1e6 mu 0.5 damping 0.3");
        const int shape = s.sim.shapes.add_trimer("t", 0.3);
        s.grain(shape, {-1.1, 0.4}, 1.0, 0.3, 1.0, {1.2, 0.1}, 2.0);
        s.grain(shape, {1.1, -0.3}, 0.8, 1.1, 2.0, {-0.9, 0.3}, -1.0);
        s.disc({0.1, 2.2}, 0.6, 1.5, {0.0, -1.5}, 3.0);
        const double m = s.sim.min_grain_mass();
        const double dt = 0.1 * std::sqrt(m / 1e6);
        s.integrator(integ);
        s.dt(dt);
        s.setup();
        // Leap-frog's setup half kick is internal: take the reference after it.
        const Vec2 p0 = s.momentum();
        const double L0 = angular_momentum(s.sim);
        const double pscale = 3.0; // |p| of the grains, for the relative tolerance
        double L_worst = 0.0;
        long long contact_steps = 0;
        for (double t = 0; t < 1.0; t += dt) {
            s.step();
            const Vec2 p = s.momentum();
            ASSERT_NEAR(p.x, p0.x, 1e-12 * pscale);
            ASSERT_NEAR(p.y, p0.y, 1e-12 * pscale);
            L_worst = std::max(L_worst, std::abs(angular_momentum(s.sim) - L0));
            bool any = false;
            for (const auto& f : s.sim.grains.f) any = any || f.x != 0.0 || f.y != 0.0;
            contact_steps += any ? 1 : 0;
        }
        EXPECT_GT(contact_steps, 30); // one contact lasts ~30 steps here
        RecordProperty(std::string(integ) + "_L_drift", std::to_string(L_worst / std::abs(L0)));
        if (std::string(integ) == "gear3")
            EXPECT_LT(L_worst, 1e-4 * std::abs(L0)); // not exactly conserved by the predictor
        else
            EXPECT_LT(L_worst, 1e-12 * (std::abs(L0) + 1.0));
    }
}

TEST(ClosedBox, EnergyBoundedUndampedAndNonIncreasingWithDissipation) {
    // 60 discs of two sizes with random velocities in a closed box, 40 collision times.
    auto run = [](const std::string& coeff, const std::string& integrator) {
        Scene s;
        s.box(0, 12, 0, 12);
        s.pair(coeff);
        std::mt19937_64 rng(7);
        for (int k = 0; k < 60; ++k) {
            const int row = k / 8, col = k % 8;
            const double r = (k % 3 == 0) ? 0.6 : 0.45;
            const Vec2 v{uniform01(rng) - 0.5, uniform01(rng) - 0.5};
            s.disc({1.0 + 1.4 * col, 1.0 + 1.4 * row}, r, 1.0, 2.0 * v, uniform01(rng) - 0.5);
        }
        const double dt = 0.1 * std::sqrt(s.sim.min_grain_mass() / 1e5);
        s.record_contacts();
        s.integrator(integrator);
        s.dt(dt);
        s.setup();
        std::vector<double> e{s.energy()};
        for (int k = 0; k < 20000; ++k) {
            s.step();
            e.push_back(s.energy());
        }
        return e;
    };
    for (const char* integ : {"verlet", "gear3"}) {
        SCOPED_TRACE(integ);
        const auto elastic = run("kn 1e5 mu 0 damping 0", integ);
        const double e0 = elastic.front();
        double worst = 0.0;
        for (double e : elastic) worst = std::max(worst, std::abs(e - e0) / e0);
        // h = 0.1 for the lightest disc: Verlet's shadow gap is h^2/4 = 2.5e-3 of the energy in
        // the springs, a fraction of the total; gear3 damps by ~h^5 per unit time (tiny).
        EXPECT_LT(worst, 2.5e-3);
        RecordProperty(std::string(integ) + "_box_elastic_worst", std::to_string(worst));

        const auto lossy = run("kn 1e5 mu 0.5 damping 0.3", integ);
        double running_min = lossy.front(), rise = 0.0;
        for (double e : lossy) {
            rise = std::max(rise, (e - running_min) / lossy.front());
            running_min = std::min(running_min, e);
        }
        RecordProperty(std::string(integ) + "_box_lossy_rise_final",
                       std::to_string(rise) + " " + std::to_string(lossy.back() / lossy.front()));
        EXPECT_LT(rise, 2.5e-3); // never above its past minimum by more than the shadow gap
        EXPECT_LT(lossy.back(), 0.5 * lossy.front()) << "dissipation must take energy away";
    }
}

} // namespace
} // namespace granula::test
