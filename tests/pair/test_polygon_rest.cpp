// pair_style polygon/shadow at rest and on an incline (doc/model/polygon-contact.md,
// doc/model/physics-checks.md, sections 4-5):
// targets are statics worked by hand (mg/2 per point, h = mg / (2 kn), Coulomb's
// a = g (sin th - mu cos th), the moment balance of the two points), not values from the code.
#include "styles/pair/polygon_shadow.h"
#include "support/Scene.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

using namespace granula;

namespace {

constexpr double pi = std::numbers::pi;
const double regular_alpha = 1.0 - std::sqrt(3.0) / 2.0;

struct PolygonScene : test::Scene {
    explicit PolygonScene(const std::string& coeff) {
        pair_style("polygon/shadow");
        pair(coeff);
    }
    PolygonShadowPair& poly() { return dynamic_cast<PolygonShadowPair&>(*sim.pair); }
    /// Lowest world y of grain row g's vertices (size 1 shapes at unit scale times size).
    double lowest(int shape, double size, double angle) const {
        const ShapeInfo& s = sim.shapes[shape];
        double y = 1e300;
        for (int k = 0; k < s.count; ++k) {
            const Vec2 p = rotate(sim.shapes.vertex[s.first + k], std::cos(angle), std::sin(angle));
            y = std::min(y, size * p.y);
        }
        return y;
    }
    std::vector<ContactPoint> grain_points() const {
        std::vector<ContactPoint> points;
        for (const auto& p : sim.contacts.points)
            if (!p.with_wall()) points.push_back(p);
        return points;
    }
};

// T1: a regular hexagon dropped from a tiny tilt settles flat on the floor: two points, each
// mg/2 with h = mg/(2 kn), angle flat, no drift.
class HexagonOnWall : public ::testing::TestWithParam<double> {};

TEST_P(HexagonOnWall, SettlesFlatOnTwoPointsCarryingHalfTheWeight) {
    const double tilt = GetParam(), g = 1.0, kn = 1e5;
    PolygonScene s("kn 1e5 mu 0.3 damping 0.3");
    s.box(-5, 5, 0, 10);
    s.walls_only({ylo});
    const int shape = s.hexagon_shape(regular_alpha);
    const double angle = pi / 2 + tilt; // a flat edge down
    const int h = s.grain(shape, {0.3, -s.lowest(shape, 1.0, angle) + 1e-6}, 1.0, angle);
    s.integrator("verlet");
    s.gravity(g, 0, -1);
    s.record_contacts();
    s.dt(2e-4);
    s.setup();
    s.step(15000);
    const double m = s.sim.grains.mass[h];
    const Vec2 x_mid = s.sim.grains.x[h];
    const double theta_mid = s.sim.grains.theta[h];
    const long long created = s.poly().springs_created();
    s.step(5000);
    const auto& pts = s.sim.contacts.points;
    ASSERT_EQ(pts.size(), 2u);
    for (const auto& p : pts) {
        EXPECT_EQ(p.type, ContactType::edge_edge);
        EXPECT_EQ(p.points_in_pair, 2);
        EXPECT_NEAR(p.fn, m * g / 2, 1e-6 * m * g / 2);
        EXPECT_NEAR(p.overlap, m * g / (2 * kn), 1e-6 * m * g / (2 * kn));
        EXPECT_NEAR(p.n.y, -1.0, 1e-12);
    }
    const Grains& gr = s.sim.grains;
    // Flat: the regular hexagon's edge normals are at 60k degrees, so the angle is pi/2 mod pi/3.
    EXPECT_NEAR(std::remainder(gr.theta[h] - pi / 2, pi / 3), 0.0, 1e-9);
    EXPECT_LT(std::abs(gr.x[h].x - x_mid.x), 1e-12);
    EXPECT_LT(std::abs(gr.theta[h] - theta_mid), 1e-12);
    EXPECT_EQ(s.poly().springs_created(), created); // no spring lost in the second half
    EXPECT_LT(s.sim.kinetic_energy(), 1e-20 * m * g);
}

INSTANTIATE_TEST_SUITE_P(Tilts, HexagonOnWall, ::testing::Values(1e-9, 1e-6, 1e-4));

// T5: a hexagon on a fixed identical hexagon, exactly aligned or tilted by delta; with or without
// a lateral load of 0.05 g. Exactly two points, the weight shared as statics says, no reference
// flip, no spring reset and no drift once settled.
struct StackCase {
    double tilt;
    double lateral; ///< horizontal gravity component, fraction of g
    double alpha;
};

class HexagonOnHexagon : public ::testing::TestWithParam<StackCase> {};

TEST_P(HexagonOnHexagon, RestsOnTwoPointsWithoutFlipOrDrift) {
    const StackCase c = GetParam();
    const double g = 1.0, kn = 1e5;
    PolygonScene s("kn 1e5 mu 0.3 damping 0.3");
    s.box(-10, 10, -10, 10, false);
    const int shape = s.hexagon_shape(c.alpha);
    // A long edge up on the bottom grain, a long edge down on the top one (3-fold shapes).
    const int bottom = s.grain(shape, {0, 0}, 1.0, -pi / 2);
    const double top_y = -s.lowest(shape, 1.0, pi / 2) - s.lowest(shape, 1.0, pi / 2 + c.tilt);
    const int top = s.grain(shape, {0, top_y + 1e-6}, 1.0, pi / 2 + c.tilt);
    s.group("top", {top});
    s.integrator("verlet", "top");
    const double gy = 1.0 / std::sqrt(1.0 + c.lateral * c.lateral);
    s.gravity(g, c.lateral, -1.0);
    s.record_contacts();
    s.dt(2e-4);
    s.setup();
    s.step(15000);
    const Vec2 x_mid = s.sim.grains.x[top];
    const long long flips = s.poly().reference_switches();
    const long long created = s.poly().springs_created();
    s.step(5000);
    const double m = s.sim.grains.mass[top];
    const auto pts = s.grain_points();
    ASSERT_EQ(pts.size(), 2u);
    EXPECT_EQ(pts[0].i, bottom);
    double fsum = 0.0;
    for (const auto& p : pts) {
        EXPECT_EQ(p.type, ContactType::edge_edge);
        EXPECT_NEAR(p.n.y, 1.0, 1e-9);                  // from the bottom (i) to the top (j)
        EXPECT_NEAR(p.fn, kn * p.overlap, 1e-9 * p.fn); // at rest: no damping force
        fsum += p.force().y;                            // on the top (j)
    }
    EXPECT_NEAR(fsum, m * g * gy, 1e-9 * m * g);
    if (c.lateral == 0.0) {
        // Statics of the two points: a tilted top that rocked flat has stuck a little off centre
        // (friction), so the weight splits by the lever arms of the points about its centroid.
        const double xc = s.sim.grains.x[top].x;
        const ContactPoint& l = pts[0].x.x < pts[1].x.x ? pts[0] : pts[1];
        const ContactPoint& r = pts[0].x.x < pts[1].x.x ? pts[1] : pts[0];
        const double span = r.x.x - l.x.x;
        EXPECT_NEAR(l.fn, m * g * (r.x.x - xc) / span, 1e-6 * m * g);
        EXPECT_NEAR(r.fn, m * g * (xc - l.x.x) / span, 1e-6 * m * g);
        if (c.tilt <= 1e-9) { // aligned: centred, mg/2 each
            EXPECT_NEAR(l.fn, m * g / 2, 1e-6 * m * g / 2);
            EXPECT_NEAR(r.fn, m * g / 2, 1e-6 * m * g / 2);
        }
    }
    EXPECT_EQ(s.poly().reference_switches(), flips);
    EXPECT_EQ(s.poly().springs_created(), created);
    EXPECT_LT(norm(s.sim.grains.x[top] - x_mid), 1e-12);
    EXPECT_LT(s.sim.kinetic_energy(), 1e-20 * m * g);
}

INSTANTIATE_TEST_SUITE_P(
    Stacks, HexagonOnHexagon,
    ::testing::Values(StackCase{0.0, 0.0, regular_alpha}, StackCase{1e-9, 0.0, regular_alpha},
                      StackCase{1e-6, 0.0, regular_alpha}, StackCase{1e-4, 0.0, regular_alpha},
                      StackCase{1e-9, 0.05, regular_alpha}, StackCase{1e-4, 0.05, regular_alpha},
                      StackCase{1e-6, 0.05, 0.3}));

// T2/T2b: a square (side sqrt 2) on an incline made by tilting gravity, on a wall or on a fixed
// long rectangle (the grain-grain path, whose springs are keyed by feature pairs).
class SquareOnIncline : public ::testing::TestWithParam<bool> {
protected:
    struct Run {
        PolygonScene s;
        int square = 0;
        explicit Run(const std::string& coeff) : s(coeff) {}
    };
    static std::unique_ptr<Run> make(bool on_polygon, double theta, double mu) {
        auto r = std::make_unique<Run>("kn 1e5 ktkn 1 mu " + std::to_string(mu) + " damping 0.3");
        PolygonScene& s = r->s;
        const double a = std::sqrt(0.5);
        const int sq = s.polygon_shape("square", {{-a, -a}, {a, -a}, {a, a}, {-a, a}});
        double floor = 0.0;
        if (on_polygon) {
            s.box(-30, 30, -5, 30, false);
            const int slab =
                s.polygon_shape("slab", {{-20, -0.5}, {20, -0.5}, {20, 0.5}, {-20, 0.5}});
            s.grain(slab, {0, -0.5}, 1.0);
        } else {
            s.box(-30, 30, 0, 30);
            s.walls_only({ylo});
        }
        // Start at the static overlap so the transient is small.
        const double h0 = 2.0 * std::cos(theta) / (2 * 1e5);
        r->square = s.grain(sq, {0, floor + a - h0}, 1.0);
        s.group("moving", {r->square});
        s.integrator("verlet", "moving");
        s.gravity_angle(1.0, theta);
        s.record_contacts();
        s.dt(2e-4);
        s.setup();
        return r;
    }
};

TEST_P(SquareOnIncline, SticksWithoutCreepBelowTheFrictionAngle) {
    const double theta = 20.0 * pi / 180.0, mu = 0.5; // tan(theta) = 0.364 < mu
    auto r = make(GetParam(), theta, mu);
    r->s.step(20000);
    const Vec2 x0 = r->s.sim.grains.x[r->square];
    const long long created = r->s.poly().springs_created();
    r->s.step(10000);
    const Vec2 x1 = r->s.sim.grains.x[r->square];
    EXPECT_LT(std::abs(x1.x - x0.x), 1e-12);
    EXPECT_EQ(r->s.poly().springs_created(), created);
    int points = 0;
    for (const auto& p : r->s.sim.contacts.points) {
        EXPECT_FALSE(p.sliding);
        ++points;
    }
    EXPECT_EQ(points, 2);
}

TEST_P(SquareOnIncline, SlidesWithCoulombAccelerationAboveIt) {
    const double theta = 30.0 * pi / 180.0, mu = 0.3;
    auto r = make(GetParam(), theta, mu);
    r->s.step(2500);
    const double v0 = r->s.sim.grains.v[r->square].x;
    r->s.step(5000);
    const double v1 = r->s.sim.grains.v[r->square].x;
    const double a = (v1 - v0) / (5000 * 2e-4);
    const double expected = std::sin(theta) - mu * std::cos(theta); // 0.24019 g
    EXPECT_NEAR(a, expected, 0.01 * expected);
    // Moment balance about the centroid, at height H = L/2 over the contact of length L:
    // f_down / f_up = (1 + 2 mu H / L) / (1 - 2 mu H / L) = (1 + mu) / (1 - mu).
    double down = 0.0, up = 0.0;
    for (int k = 0; k < 200; ++k) {
        r->s.step();
        const auto& pts = r->s.sim.contacts.points;
        ASSERT_EQ(pts.size(), 2u);
        for (const auto& p : pts) {
            EXPECT_TRUE(p.sliding);
            (p.x.x > r->s.sim.grains.x[r->square].x ? down : up) += p.fn;
        }
    }
    EXPECT_NEAR(down / up, (1 + mu) / (1 - mu), 0.01 * (1 + mu) / (1 - mu));
}

std::string floor_name(const ::testing::TestParamInfo<bool>& floor) {
    return floor.param ? "OnPolygon" : "OnWall";
}
INSTANTIATE_TEST_SUITE_P(Floors, SquareOnIncline, ::testing::Values(false, true), floor_name);

} // namespace
