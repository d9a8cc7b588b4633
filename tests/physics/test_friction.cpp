// Coulomb friction and the tangential spring (doc/model/physics-checks.md, section 4;
// doc/model/contact-law.md):
//  - a disc sliding on the floor decelerates at mu g and spins up at 2 mu g / R until it rolls
//    at 2/3 of its initial speed; a clump sliding on two lobes decelerates at mu g;
//  - a disc on an incline rolls with a = 2/3 g sin(th) when tan(th) <= 3 mu and slides with
//    a = g (sin th - mu cos th) otherwise;
//  - a clump resting on two lobes sticks for tan(th) < mu (no creep) and slides with
//    a = g (sin th - mu cos th) otherwise (below its tipping angle);
//  - oblique impact in gross sliding: v_t' = v_t - mu (1 + e) v_n, w' R = 2 mu (1 + e) v_n;
//  - the tangential spring is carried by the contact frame: a rigid rotation of a pair keeps
//    its spring force, turned with the normal; a rotated scene gives the same forces.
#include "support/Scene.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace granula::test {
namespace {

constexpr double pi = std::numbers::pi;
constexpr double g = 9.81, R = 0.01, rho = 2600.0, kn = 1e7;

/// A disc resting on the floor (ylo) at its equilibrium overlap, incline angle `th` (gravity
/// tilted towards +x), friction mu, initial velocity v0 along the floor.
struct Track {
    std::vector<double> t, x, v, omega;
};
Track disc_on_floor(double th, double mu, double v0, double duration) {
    Scene s;
    s.box(-10, 10, 0, 10);
    s.walls_only({ylo});
    s.pair("kn 1e7 mu " + std::to_string(mu) + " damping 0.5");
    const double m = rho * pi * R * R;
    const int a = s.disc({0.0, R - m * g * std::cos(th) / kn}, R, rho, {v0, 0.0});
    s.gravity_angle(g, th);
    s.integrator("verlet");
    const double dt = 0.05 * std::sqrt(m / kn);
    s.dt(dt);
    s.setup();
    Track tr;
    for (double t = 0; t < duration; t += dt) {
        s.step();
        tr.t.push_back(s.sim.time);
        tr.x.push_back(s.sim.grains.x[a].x);
        tr.v.push_back(s.sim.grains.v[a].x);
        tr.omega.push_back(s.sim.grains.omega[a]);
    }
    return tr;
}

/// Mean slope of `y` between times t1 and t2 (samples at the nearest steps).
double slope(const Track& tr, const std::vector<double>& y, double t1, double t2) {
    auto at = [&](double t) {
        return static_cast<std::size_t>(std::lower_bound(tr.t.begin(), tr.t.end(), t) -
                                        tr.t.begin());
    };
    const std::size_t i = at(t1), j = at(t2);
    return (y[j] - y[i]) / (tr.t[j] - tr.t[i]);
}

TEST(Coulomb, DiscSlidingOnTheFloorDeceleratesAtMuG) {
    const double mu = 0.3, v0 = 1.0;
    const double t_roll = v0 / (3.0 * mu * g); // sliding ends: v0 - mu g t = 2 mu g t
    const Track tr = disc_on_floor(0.0, mu, v0, 1.5 * t_roll);
    RecordProperty("a_over_mug",
                   std::to_string(-slope(tr, tr.v, 0.1 * t_roll, 0.9 * t_roll) / (mu * g)));
    RecordProperty("v_final_over_v0", std::to_string(tr.v.back() / v0));
    EXPECT_NEAR(slope(tr, tr.v, 0.1 * t_roll, 0.9 * t_roll), -mu * g, 0.01 * mu * g);
    EXPECT_NEAR(slope(tr, tr.omega, 0.1 * t_roll, 0.9 * t_roll), -2.0 * mu * g / R,
                0.01 * 2.0 * mu * g / R);
    // Then it rolls: v = 2/3 v0 and v = -omega R.
    EXPECT_NEAR(tr.v.back(), 2.0 / 3.0 * v0, 0.005 * v0);
    EXPECT_NEAR(-tr.omega.back() * R, tr.v.back(), 0.005 * v0);
}

TEST(Coulomb, DiscOnInclineRollsOrSlides) {
    { // tan 20deg = 0.36 <= 3 mu = 0.9: rolls without slipping
        const double th = 20.0 * pi / 180.0, mu = 0.3;
        const Track tr = disc_on_floor(th, mu, 0.0, 0.05);
        const double a = 2.0 / 3.0 * g * std::sin(th);
        RecordProperty("roll_a_ratio", std::to_string(slope(tr, tr.v, 0.01, 0.05) / a));
        EXPECT_NEAR(slope(tr, tr.v, 0.01, 0.05), a, 0.01 * a);
        EXPECT_NEAR(slope(tr, tr.omega, 0.01, 0.05), -a / R, 0.01 * a / R);
    }
    { // tan 50deg = 1.19 > 3 mu = 0.6: slides
        const double th = 50.0 * pi / 180.0, mu = 0.2;
        const Track tr = disc_on_floor(th, mu, 0.0, 0.05);
        const double a = g * (std::sin(th) - mu * std::cos(th));
        const double alpha = 2.0 * mu * g * std::cos(th) / R;
        RecordProperty("slide_a_ratio", std::to_string(slope(tr, tr.v, 0.01, 0.05) / a));
        EXPECT_NEAR(slope(tr, tr.v, 0.01, 0.05), a, 0.01 * a);
        EXPECT_NEAR(slope(tr, tr.omega, 0.01, 0.05), -alpha, 0.01 * alpha);
    }
}

/// The study's trimer (alpha 0.5, tipping angle 30deg) standing on two lobes on the floor.
Track clump_on_floor(double th, double mu, double v0, double duration, double* rotation) {
    Scene s;
    s.box(-10, 10, 0, 10);
    s.walls_only({ylo});
    s.pair("kn 1e7 mu " + std::to_string(mu) + " damping 0.5");
    const int shape = s.sim.shapes.add_trimer("t", 0.5);
    const TrimerGeometry geo = trimer_geometry(0.5);
    const double m = rho * s.sim.shapes[shape].area * R * R;
    // Member 0 up (angle 90deg): the other two lobes rest on the floor, each carrying m g / 2.
    const double y = R * (geo.r + geo.d / 2.0) - m * g * std::cos(th) / (2.0 * kn);
    const int a = s.grain(shape, {0.0, y}, R, pi / 2.0, rho, {v0, 0.0});
    s.gravity_angle(g, th);
    s.integrator("verlet");
    const double dt = 0.05 * std::sqrt(m / kn);
    s.dt(dt);
    s.setup();
    Track tr;
    for (double t = 0; t < duration; t += dt) {
        s.step();
        tr.t.push_back(s.sim.time);
        tr.x.push_back(s.sim.grains.x[a].x);
        tr.v.push_back(s.sim.grains.v[a].x);
        tr.omega.push_back(s.sim.grains.omega[a]);
        *rotation = std::max(*rotation, std::abs(s.sim.grains.theta[a] - pi / 2.0));
    }
    return tr;
}

TEST(Coulomb, ClumpSlidingOnTwoLobesDeceleratesAtMuG) {
    const double mu = 0.3, v0 = 0.5;
    double rotation = 0.0;
    const Track tr = clump_on_floor(0.0, mu, v0, 0.15, &rotation);
    RecordProperty("clump_a_over_mug", std::to_string(-slope(tr, tr.v, 0.02, 0.15) / (mu * g)));
    EXPECT_NEAR(slope(tr, tr.v, 0.02, 0.15), -mu * g, 0.01 * mu * g);
    EXPECT_LT(rotation, 0.01) << "mu = 0.3 < tan 30deg: it slides without tipping";
}

TEST(Coulomb, ClumpOnInclineSticksBelowMuAndSlidesAbove) {
    const double mu = 0.3;
    { // tan 6deg = 0.105 < mu (and the undamped tangential overshoot, 2x, stays below mu)
        const double th = 6.0 * pi / 180.0;
        double rotation = 0.0;
        const Track tr = clump_on_floor(th, mu, 0.0, 0.2, &rotation);
        // The springs take the load: an elastic offset of order m g sin(th) / (2 kt) (rocking on
        // the two lobes adds to it), no creep.
        const double m = rho * 2.2203 * R * R;
        const double offset = m * g * std::sin(th) / (2.0 * kn);
        double late_min = 1e300, late_max = -1e300, early_min = 1e300, early_max = -1e300;
        for (std::size_t k = 0; k < tr.t.size(); ++k) {
            if (tr.t[k] < 0.1) {
                early_min = std::min(early_min, tr.x[k]);
                early_max = std::max(early_max, tr.x[k]);
            } else {
                late_min = std::min(late_min, tr.x[k]);
                late_max = std::max(late_max, tr.x[k]);
            }
        }
        RecordProperty("stick_band_over_offset",
                       std::to_string(std::max(std::abs(late_max), std::abs(late_min)) / offset));
        RecordProperty("stick_creep_m", std::to_string(late_max - early_max));
        EXPECT_LT(std::max(std::abs(late_max), std::abs(late_min)), 10.0 * offset);
        // Zero creep: the second half oscillates inside the band of the first.
        EXPECT_LE(late_max, early_max + 1e-3 * offset);
        EXPECT_GE(late_min, early_min - 1e-3 * offset);
        EXPECT_LT(rotation, 1e-3);
    }
    { // tan 25deg = 0.47 > mu, below the tipping angle 30deg: slides
        const double th = 25.0 * pi / 180.0;
        double rotation = 0.0;
        const Track tr = clump_on_floor(th, mu, 0.0, 0.1, &rotation);
        const double a = g * (std::sin(th) - mu * std::cos(th));
        RecordProperty("clump_slide_a_ratio", std::to_string(slope(tr, tr.v, 0.02, 0.1) / a));
        EXPECT_NEAR(slope(tr, tr.v, 0.02, 0.1), a, 0.01 * a);
        EXPECT_LT(rotation, 0.01);
    }
}

TEST(Coulomb, ObliqueImpactInGrossSliding) {
    // Disc hits the floor with v_n = 1, v_t = 6 (psi = v_t / (mu v_n) = 20 >> 3 (1 + e)). Stiff
    // (kn = 1e9): the model's contact point sits h/2 inside the disc, which shortens the lever
    // arm by ~0.4 h_max; at h_max / R = 0.3% that is 0.1%, inside the tolerance.
    const double mu = 0.3, vn = 1.0, vt = 6.0, zeta = 0.2;
    Scene s;
    s.box(-10, 10, 0, 10);
    s.walls_only({ylo});
    s.pair("kn 1e9 mu 0.3 damping " + std::to_string(zeta));
    const int a = s.disc({0.0, R + 1e-6}, R, rho, {vt, -vn});
    const double m = s.sim.grains.mass[a];
    s.integrator("verlet");
    s.dt(0.01 * std::sqrt(m / 1e9));
    s.setup();
    for (int k = 0; k < 2000; ++k) s.step();
    const Grains& gr = s.sim.grains;
    ASSERT_GT(gr.v[a].y, 0.0) << "the disc must have bounced";
    const double e = gr.v[a].y / vn;
    RecordProperty("oblique_e_vt_ratio_w_ratio",
                   std::to_string(e) + " " +
                       std::to_string(gr.v[a].x / (vt - mu * (1.0 + e) * vn)) + " " +
                       std::to_string(-gr.omega[a] * R / (2.0 * mu * (1.0 + e) * vn)));
    EXPECT_NEAR(gr.v[a].x, vt - mu * (1.0 + e) * vn, 2e-3 * vt);
    EXPECT_NEAR(-gr.omega[a] * R, 2.0 * mu * (1.0 + e) * vn, 5e-3 * 2.0 * mu * (1.0 + e) * vn);
}

TEST(TangentialSpring, RigidRotationOfThePairKeepsTheSpringForce) {
    // Kinematics prescribed (no integrator): disc A at the origin, disc B touching it. First A
    // spins, loading the spring by a hand-worked amount; then the pair turns rigidly by 90deg,
    // which slides nothing, so the spring force must keep its magnitude and turn with the normal.
    Scene s;
    s.box(-10, 10, -10, 10, false);
    s.pair("kn 1e6 kt 1e6 mu 10 damping 0");
    const double h0 = 1e-3, w = 0.2, dt = 1e-4;
    const int a = s.disc({0.0, 0.0}, 1.0);
    const int b = s.disc({2.0 - h0, 0.0}, 1.0);
    s.record_contacts();
    s.dt(dt);
    Grains& gr = s.sim.grains;
    gr.omega[a] = w;
    s.setup();
    const int load_steps = 50;
    s.step(load_steps);
    ASSERT_EQ(s.sim.contacts.points.size(), 1u);
    // Relative tangential velocity of B's point: -(w x r_contact) . t, r = 1 - h0/2.
    const double xi = -w * (1.0 - h0 / 2.0) * dt * load_steps;
    EXPECT_NEAR(s.sim.contacts.points[0].ft, -1e6 * xi, 1e-9 * std::abs(1e6 * xi));
    const Vec2 f_before = gr.f[b];
    ASSERT_GT(std::abs(f_before.y), 0.1) << "the spring must carry a tangential force";

    const int turn_steps = 400;
    const double omega = (pi / 2.0) / (turn_steps * dt);
    const Vec2 xb0 = gr.x[b];
    for (int k = 1; k <= turn_steps; ++k) {
        const double angle = omega * dt * k;
        gr.x[b] = rotate(xb0, std::cos(angle), std::sin(angle));
        gr.theta[b] = angle;
        gr.v[b] = cross(omega, gr.x[b]);
        gr.omega[a] = gr.omega[b] = omega;
        s.step();
    }
    const Vec2 expected = rotate(f_before, 0.0, 1.0); // turned by 90deg
    EXPECT_NEAR(gr.f[b].x, expected.x, 1e-6 * norm(f_before));
    EXPECT_NEAR(gr.f[b].y, expected.y, 1e-6 * norm(f_before));
    EXPECT_NEAR(s.sim.contacts.points[0].ft, -1e6 * xi, 1e-6 * std::abs(1e6 * xi));
}

TEST(TangentialSpring, RotatedSceneGivesTheSameForces) {
    // An oblique frictional disc-disc collision, and the same scene turned by 0.7 rad: forces,
    // spins and outgoing speeds agree (objectivity of the tangential spring).
    auto run = [](double angle) {
        Scene s;
        s.box(-20, 20, -20, 20, false);
        s.pair("kn 1e6 mu 0.4 damping 0.2");
        const double c = std::cos(angle), sn = std::sin(angle);
        s.disc(rotate({-1.0, 0.3}, c, sn), 1.0, 1.0, rotate({1.0, 0.0}, c, sn), 1.0);
        s.disc(rotate({1.05, -0.2}, c, sn), 0.8, 1.0, rotate({-0.5, 0.2}, c, sn), -2.0);
        s.record_contacts();
        s.integrator("verlet");
        s.dt(1e-5);
        s.setup();
        std::vector<double> ft;
        for (int k = 0; k < 40000; ++k) {
            s.step();
            if (!s.sim.contacts.points.empty()) ft.push_back(s.sim.contacts.points[0].ft);
        }
        const Grains& gr = s.sim.grains;
        return std::tuple{ft, rotate(gr.v[0], c, -sn), gr.omega[0], gr.omega[1]};
    };
    const auto [ft0, v0, w0a, w0b] = run(0.0);
    const auto [ft1, v1, w1a, w1b] = run(0.7);
    ASSERT_GT(ft0.size(), 100u);
    ASSERT_EQ(ft0.size(), ft1.size());
    double largest = 0.0;
    for (std::size_t k = 0; k < ft0.size(); ++k) {
        EXPECT_NEAR(ft0[k], ft1[k], 1e-7 * (std::abs(ft0[k]) + 1.0));
        largest = std::max(largest, std::abs(ft0[k]));
    }
    EXPECT_GT(largest, 1.0);
    EXPECT_NEAR(v0.x, v1.x, 1e-8);
    EXPECT_NEAR(v0.y, v1.y, 1e-8);
    EXPECT_NEAR(w0a, w1a, 1e-7);
    EXPECT_NEAR(w0b, w1b, 1e-7);
}

} // namespace
} // namespace granula::test
