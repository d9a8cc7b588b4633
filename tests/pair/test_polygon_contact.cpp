// pair_style polygon/shadow in motion (doc/model/polygon-contact.md): energy of frictionless
// undamped collisions converges at the integrator's order, momentum is conserved to round-off,
// forces transform exactly under i <-> j and rigid motions, springs survive a reference switch,
// corner-to-corner impacts stay finite and repulsive, restarts reproduce the springs, bad input is
// an InputError naming the word.
#include "core/Binary.h"
#include "core/Error.h"
#include "styles/pair/polygon_shadow.h"
#include "support/Scene.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <random>
#include <set>

using namespace granula;

namespace {

constexpr double pi = std::numbers::pi;

struct PolygonScene : test::Scene {
    explicit PolygonScene(const std::string& coeff) {
        pair_style("polygon/shadow");
        pair(coeff);
    }
    PolygonShadowPair& poly() { return dynamic_cast<PolygonShadowPair&>(*sim.pair); }
    double angular_momentum() const {
        double L = 0.0;
        const Grains& g = sim.grains;
        for (std::size_t i = 0; i < g.count(); ++i)
            L += g.mass[i] * cross(g.x[i], g.v[i]) + g.inertia[i] * g.omega[i];
        return L;
    }
};

struct Collision {
    double theta_a, theta_b, omega_a, omega_b, direction, offset;
};

/// Relative energy error of one collision of two free alpha = 0.3 hexagons (R = 1, rho = 1,
/// kn = 1e5, impact speed 1), measured once the bounding circles separate; < 0 if they missed.
struct CollisionResult {
    double energy_error = -1.0;
    double momentum_error = 0.0, angular_error = 0.0;
};

CollisionResult collide_pair(const Collision& c, double dt, const std::string& mode) {
    PolygonScene s("kn 1e5 mu 0 damping 0 normal " + mode);
    s.box(-50, 50, -50, 50, false);
    const int shape = s.hexagon_shape(0.3);
    const Vec2 u{std::cos(c.direction), std::sin(c.direction)};
    const double reach = 2.0 + 0.01; // bounding circles 0.01 apart along the approach
    const double along = std::sqrt(std::max(reach * reach - c.offset * c.offset, 0.0));
    const int a = s.grain(shape, {0, 0}, 1.0, c.theta_a, 1.0, {}, c.omega_a);
    const int b =
        s.grain(shape, -along * u + c.offset * perp(u), 1.0, c.theta_b, 1.0, u, c.omega_b);
    s.integrator("verlet");
    s.record_contacts();
    s.dt(dt);
    s.setup();
    const double e0 = s.sim.kinetic_energy();
    const Vec2 p0 = s.momentum();
    const double l0 = s.angular_momentum();
    bool touched = false;
    const long long max_steps = static_cast<long long>(1.5 / dt);
    CollisionResult out;
    for (long long k = 0; k < max_steps; ++k) {
        s.step();
        touched = touched || !s.sim.contacts.points.empty();
        const double d = norm(s.sim.grains.x[b] - s.sim.grains.x[a]);
        if (touched && d > 2.0 && s.sim.contacts.points.empty()) {
            out.energy_error = std::abs(s.sim.kinetic_energy() - e0) / e0;
            out.momentum_error = norm(s.momentum() - p0) / norm(p0);
            out.angular_error = std::abs(s.angular_momentum() - l0);
            return out;
        }
    }
    return out;
}

} // namespace

namespace {

// T4: random collisions; the edge mode's energy error (max over collisions, not the median)
// falls by ~4 per halving of dt (velocity Verlet is second order for a smooth potential).
TEST(PolygonShadowEnergy, CollisionErrorShrinksAtSecondOrderForEdgeMode) {
    std::mt19937_64 rng(2024);
    std::uniform_real_distribution<double> angle(0.0, 2 * pi), spin(-1.0, 1.0), offset(-1.2, 1.2);
    std::vector<Collision> cases;
    for (int k = 0; k < 40; ++k)
        cases.push_back({angle(rng), angle(rng), spin(rng), spin(rng), angle(rng), offset(rng)});
    const double dts[3] = {4e-4, 2e-4, 1e-4};
    double worst[3] = {0, 0, 0};
    int hits = 0;
    for (const Collision& c : cases) {
        double err[3];
        bool hit = true;
        for (int d = 0; d < 3; ++d) {
            const CollisionResult r = collide_pair(c, dts[d], "edge");
            err[d] = r.energy_error;
            hit = hit && r.energy_error >= 0;
            if (r.energy_error >= 0) {
                EXPECT_LT(r.momentum_error, 1e-10);
                EXPECT_LT(r.angular_error, 1e-9);
            }
        }
        if (!hit) continue;
        ++hits;
        for (int d = 0; d < 3; ++d) worst[d] = std::max(worst[d], err[d]);
    }
    ASSERT_GE(hits, 25);
    const double order1 = std::log2(worst[0] / worst[1]), order2 = std::log2(worst[1] / worst[2]);
    RecordProperty("worst_4e-4", std::to_string(worst[0]));
    RecordProperty("worst_2e-4", std::to_string(worst[1]));
    RecordProperty("worst_1e-4", std::to_string(worst[2]));
    EXPECT_GT(order1, 1.6) << worst[0] << " " << worst[1];
    EXPECT_GT(order2, 1.6) << worst[1] << " " << worst[2];
    EXPECT_LT(worst[2], 1e-3);
}

/// Largest |E(t) - E(0)| / E(0) of a closed box of frictionless, undamped hexagons: kinetic plus
/// the springs' kn h^2 / 2 (the exact potential of the edge mode, walls included).
double box_energy_error(double dt, double duration) {
    PolygonScene s("kn 1e5 mu 0 damping 0 normal edge");
    s.box(0, 12, 0, 12);
    const int shape = s.hexagon_shape(0.3);
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> angle(0.0, 2 * pi), unit(-1.0, 1.0);
    for (int a = 0; a < 5; ++a)
        for (int b = 0; b < 5; ++b)
            s.grain(shape, {1.3 + 2.35 * a, 1.3 + 2.35 * b}, 1.0, angle(rng), 1.0,
                    {unit(rng), unit(rng)}, unit(rng));
    s.integrator("verlet");
    s.record_contacts();
    s.dt(dt);
    s.setup();
    auto energy = [&] {
        double e = s.sim.kinetic_energy();
        for (const auto& p : s.sim.contacts.points) e += 0.5 * 1e5 * p.overlap * p.overlap;
        return e;
    };
    const double e0 = energy();
    double worst = 0.0;
    const long long steps = static_cast<long long>(duration / dt);
    for (long long k = 0; k < steps; ++k) {
        s.step();
        worst = std::max(worst, std::abs(energy() - e0) / e0);
    }
    return worst;
}

// T4b: many collisions (grain-grain and grain-wall) in a closed box: the energy error does not
// accumulate and shrinks at second order with dt.
TEST(PolygonShadowEnergy, ClosedBoxKeepsItsEnergy) {
    const double coarse = box_energy_error(2e-4, 2.0), fine = box_energy_error(1e-4, 2.0);
    RecordProperty("error_2e-4", std::to_string(coarse));
    RecordProperty("error_1e-4", std::to_string(fine));
    EXPECT_LT(fine, 2e-3);
    EXPECT_GT(coarse / fine, 3.0) << coarse << " " << fine;
}

// T9: exchanging the rows of i and j, or moving the whole pair rigidly, transforms the forces
// and torques exactly (up to round-off of the moved coordinates).
TEST(PolygonShadowSymmetry, SwapAndRigidMotionTransformForces) {
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> angle(0.0, 2 * pi), unit(0.0, 1.0);
    int checked = 0;
    for (int trial = 0; trial < 60; ++trial) {
        const double ta = angle(rng), tb = angle(rng), dir = angle(rng);
        const double dist = 1.6 + 0.4 * unit(rng);
        const Vec2 xb = dist * Vec2{std::cos(dir), std::sin(dir)};
        const double phi = angle(rng);
        const Vec2 shift{3.0 * unit(rng) - 1.5, 2.0 * unit(rng) - 1.0};
        const double c = std::cos(phi), s = std::sin(phi);
        auto build = [&](bool swapped, bool moved, const std::string& mode) {
            auto sc = std::make_unique<PolygonScene>("kn 1e5 mu 0 damping 0 normal " + mode);
            sc->box(-50, 50, -50, 50, false);
            const int shape = sc->hexagon_shape(0.3);
            Vec2 pa{0, 0}, pb = xb;
            double a = ta, b = tb;
            if (moved) {
                pa = rotate(pa, c, s) + shift;
                pb = rotate(pb, c, s) + shift;
                a += phi;
                b += phi;
            }
            if (swapped) {
                sc->grain(shape, pb, 1.0, b);
                sc->grain(shape, pa, 1.0, a);
            } else {
                sc->grain(shape, pa, 1.0, a);
                sc->grain(shape, pb, 1.0, b);
            }
            sc->dt(1e-4);
            sc->setup();
            return sc;
        };
        for (const char* mode : {"edge", "common"}) {
            auto base = build(false, false, mode);
            const Vec2 f = base->sim.grains.f[0];
            const double ta0 = base->sim.grains.torque[0], tb0 = base->sim.grains.torque[1];
            if (norm(f) == 0.0) continue;
            ++checked;
            const double scale = norm(f);
            EXPECT_NEAR(norm(base->sim.grains.f[1] + f), 0.0, 1e-12 * scale);
            auto sw = build(true, false, mode); // grain a is now row 1
            EXPECT_NEAR(norm(sw->sim.grains.f[1] - f), 0.0, 1e-12 * scale);
            EXPECT_NEAR(sw->sim.grains.torque[1], ta0, 1e-12 * scale);
            EXPECT_NEAR(sw->sim.grains.torque[0], tb0, 1e-12 * scale);
            auto mv = build(false, true, mode);
            EXPECT_NEAR(norm(mv->sim.grains.f[0] - rotate(f, c, s)), 0.0, 1e-7 * scale);
            EXPECT_NEAR(mv->sim.grains.torque[0], ta0, 1e-7 * scale);
            EXPECT_NEAR(mv->sim.grains.torque[1], tb0, 1e-7 * scale);
        }
    }
    EXPECT_GE(checked, 40);
}

// T6 (reference-switch sweep): a hexagon pressed on a fixed one, rotated kinematically through
// the parallel configuration while it slides. The reference edge passes from one polygon to the
// other, and the edges' ends slide past each other (each end changes from "vertex of i on edge
// of j" to "vertex of j on edge of i": new ids). Both springs survive (none is created after the
// first step) and forces change by no more than the stiffness times the points' motion per step.
TEST(PolygonShadowHistory, SpringsSurviveAReferenceSwitchAndForcesStayContinuous) {
    // Hysteresis off: the reference then follows the sign of the tilt.
    PolygonScene s("kn 1e5 ktkn 1 mu 10 damping 0 hysteresis 0");
    s.box(-10, 10, -10, 10, false);
    const int shape = s.hexagon_shape(1.0 - std::sqrt(3.0) / 2.0);
    const double H = std::sqrt(3.0) / 2.0, h0 = 1e-3, dt = 1e-4, kt = 1e5;
    s.grain(shape, {0, 0}, 1.0, pi / 2);
    const int top = s.grain(shape, {0, 2 * H - h0}, 1.0, pi / 2 + 1e-3);
    s.record_contacts();
    s.dt(dt);
    s.setup();
    const int steps = 400;
    const double dphi = -2e-3 / steps, du = 1e-6;
    Grains& g = s.sim.grains;
    g.v[top] = {du / dt, 0.0};
    g.omega[top] = dphi / dt;
    double last_ft[2] = {0, 0}, last_fn = -1.0;
    long long created_after_first = -1;
    std::set<std::uint32_t> ids;
    // Each point's material motion per step is at most du + 1.5 R |dphi|.
    const double ft_bound = 2.0 * kt * (du + 1.5 * std::abs(dphi));
    for (int k = 0; k < steps; ++k) {
        g.x[top].x += du;
        g.theta[top] += dphi;
        s.step();
        const auto& pts = s.sim.contacts.points;
        ASSERT_EQ(pts.size(), 2u) << "step " << k;
        const bool swap = pts[0].x.x > pts[1].x.x; // order the points left, right
        double fn = 0.0;
        for (int side = 0; side < 2; ++side) {
            const ContactPoint& p = pts[swap ? 1 - side : side];
            EXPECT_EQ(p.type, ContactType::edge_edge);
            fn += p.fn;
            if (k > 0) {
                EXPECT_LT(std::abs(p.ft - last_ft[side]), ft_bound) << "step " << k;
            }
            last_ft[side] = p.ft;
            ids.insert(p.feature);
        }
        if (last_fn >= 0) {
            EXPECT_LT(std::abs(fn - last_fn), 2.0 * 1e5 * std::abs(dphi)) << "step " << k;
        }
        last_fn = fn;
        if (k == 0) created_after_first = s.poly().springs_created();
    }
    EXPECT_EQ(created_after_first, 2);
    EXPECT_EQ(s.poly().springs_created(), 2);
    EXPECT_GE(s.poly().reference_switches(), 1);
    EXPECT_GE(ids.size(), 3u); // the ends did change description: the fallback was exercised
    // The springs integrated the whole sweep: |ft| grew steadily, never restarting from zero.
    EXPECT_GT(std::abs(last_ft[0]), 0.9 * kt * steps * du);
}

// Corner against corner, head on (measure zero in nature, exact here): the shadow overlap picks
// an edge of one square, so the impact deflects the pair (a corner on an edge), but it stays
// finite and repulsive, is never lost (no pass-through), and keeps energy and momentum.
TEST(PolygonShadowDegenerate, CornerToCornerImpactIsFiniteAndRepulsive) {
    for (double offset : {0.0, 1e-9, 1e-4}) {
        PolygonScene s("kn 1e5 mu 0 damping 0");
        s.box(-10, 10, -10, 10, false);
        const double a = std::sqrt(0.5);
        const int sq = s.polygon_shape("square", {{-a, -a}, {a, -a}, {a, a}, {-a, a}});
        const int l = s.grain(sq, {-1.001, 0}, 1.0, pi / 4, 1.0, {0.5, 0});
        const int r = s.grain(sq, {1.001, offset}, 1.0, pi / 4, 1.0, {-0.5, 0});
        s.integrator("verlet");
        s.record_contacts();
        s.dt(1e-4);
        s.setup();
        const double e0 = s.sim.kinetic_energy();
        const Vec2 p0 = s.momentum();
        int touching = 0;
        bool separated = false;
        double deepest = 0.0;
        const Grains& g = s.sim.grains;
        for (int k = 0; k < 20000 && !separated; ++k) {
            s.step();
            touching += s.sim.contacts.points.empty() ? 0 : 1;
            EXPECT_EQ(s.poly().spring_count(), 0u); // frictionless: no springs are kept
            for (const auto& p : s.sim.contacts.points) {
                ASSERT_TRUE(std::isfinite(p.fn) && std::isfinite(p.n.x) && std::isfinite(p.x.y));
                EXPECT_GT(dot(p.n, g.x[r] - g.x[l]), 0.0); // repulsive: from l towards r
                deepest = std::max(deepest, p.overlap);
            }
            separated = touching > 0 && norm(g.x[r] - g.x[l]) > 2.0;
        }
        EXPECT_TRUE(separated) << offset;
        EXPECT_GT(touching, 10) << offset;
        EXPECT_LT(deepest, 0.02) << offset; // ~ v sqrt(m_eff / kn): never passed through
        EXPECT_GT(dot(g.v[r] - g.v[l], g.x[r] - g.x[l]), 0.0) << offset;
        EXPECT_NEAR(s.sim.kinetic_energy(), e0, 1e-3 * e0) << offset;
        EXPECT_LT(norm(s.momentum() - p0), 1e-12) << offset;
        EXPECT_TRUE(std::isfinite(g.theta[l]) && std::isfinite(g.theta[r]));
    }
}

// Deep overlap: a small polygon almost inside a large one still gets a finite repulsive force
// and the deep-contact counter sees it.
TEST(PolygonShadowDegenerate, DeepOverlapIsRepulsiveAndCounted) {
    PolygonScene s("kn 1e5 mu 0 damping 0");
    s.box(-10, 10, -10, 10, false);
    const int big = s.hexagon_shape(0.3);
    s.grain(big, {0, 0}, 2.0, 0.3);
    s.grain(big, {0.4, 0.1}, 0.5, 1.1);
    s.dt(1e-4);
    s.setup();
    const Grains& g = s.sim.grains;
    ASSERT_TRUE(std::isfinite(g.f[1].x) && std::isfinite(g.f[1].y));
    EXPECT_GT(norm(g.f[1]), 0.0);
    EXPECT_GT(dot(g.f[1], g.x[1] - g.x[0]), 0.0); // pushes the small one out
    EXPECT_GE(s.poly().deep_contacts(), 1);
}

// Restart: the state written, read into a fresh pair of a copied scene whose neighbour list is
// rebuilt, continues bit for bit (sticking contacts: the setup force equals the saved one).
TEST(PolygonShadowRestart, SpringsRoundTripAndContinueBitForBit) {
    auto build = [] {
        auto s = std::make_unique<PolygonScene>("kn 1e5 mu 0.8 damping 0.3");
        s->box(-10, 10, 0, 20);
        s->walls_only({ylo});
        const int shape = s->hexagon_shape(0.3);
        s->grain(shape, {-1.0, 0.75}, 1.0, pi / 2);
        s->grain(shape, {1.0, 0.8}, 1.0, pi / 2 + 0.05);
        s->grain(shape, {0.0, 2.8}, 1.0, 0.4);
        s->integrator("verlet");
        s->gravity(1.0, 0.05, -1.0);
        s->dt(2e-4);
        return s;
    };
    auto a = build();
    a->setup();
    a->step(6000);
    ASSERT_GT(a->poly().spring_count(), 3u);
    BinaryWriter w;
    a->sim.pair->write_state(w);

    auto b = build();
    b->sim.grains = a->sim.grains;
    b->sim.step = a->sim.step;
    b->sim.time = a->sim.time;
    BinaryReader r(w.buffer().data(), w.buffer().size());
    b->sim.pair->read_state(r);
    BinaryWriter again; // before any compute the state passes through unchanged
    b->sim.pair->write_state(again);
    EXPECT_EQ(again.buffer(), w.buffer());
    b->setup();
    EXPECT_EQ(b->poly().spring_count(), a->poly().spring_count());
    // As read_restart does, continue from the saved forces: a setup recompute of a sliding point
    // gives -kt (-ft / kt), which may differ from ft in the last bit.
    b->sim.grains.f = a->sim.grains.f;
    b->sim.grains.torque = a->sim.grains.torque;
    for (int k = 0; k < 2000; ++k) {
        a->step();
        b->step();
    }
    for (std::size_t i = 0; i < a->sim.grains.count(); ++i) {
        EXPECT_EQ(a->sim.grains.x[i].x, b->sim.grains.x[i].x);
        EXPECT_EQ(a->sim.grains.x[i].y, b->sim.grains.x[i].y);
        EXPECT_EQ(a->sim.grains.theta[i], b->sim.grains.theta[i]);
    }
    BinaryReader bad(w.buffer().data(), 3);
    EXPECT_THROW(b->sim.pair->read_state(bad), InputError);
}

TEST(PolygonShadowInput, BadInputIsAnInputErrorNamingTheWord) {
    auto message = [](auto&& f) {
        try {
            f();
        } catch (const InputError& e) {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    {
        PolygonScene s("kn 1e5");
        EXPECT_NE(message([&] { s.pair("normal sideways"); }).find("sideways"), std::string::npos);
        EXPECT_NE(message([&] { s.pair("shrink 0.4"); }).find("shrink"), std::string::npos);
        EXPECT_NE(message([&] { s.pair("alert -1"); }).find("-1"), std::string::npos);
        EXPECT_NE(message([&] { s.pair("normal"); }).find("normal"), std::string::npos);
    }
    {
        PolygonScene s("kn 1e5");
        s.box(-10, 10, -10, 10);
        s.grain(s.hexagon_shape(0.3), {0, 0}, 1.0);
        s.disc({3, 0}, 1.0);
        s.dt(1e-4);
        const std::string m = message([&] { s.setup(); });
        EXPECT_NE(m.find("disc"), std::string::npos) << m;
        EXPECT_NE(m.find("pair_style clump"), std::string::npos) << m;
    }
    {
        test::Scene s;
        s.pair_style("polygon/shadow");
        s.box(-10, 10, -10, 10);
        s.dt(1e-4);
        EXPECT_NE(message([&] { s.setup(); }).find("kn"), std::string::npos);
    }
}

} // namespace
