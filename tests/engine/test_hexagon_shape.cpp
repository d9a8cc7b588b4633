// The study's hexagon (doc/model/shapes.md): vertices on the unit ex-circle at 120k +- beta,
// beta = 60deg - acos(1 - alpha), alpha in [1 - sqrt(3)/2, 0.5]; alpha = 0.5 is a true triangle.
// Shapes::add_hexagon's table row is checked against closed forms derived here, not from the code:
// - the polygon is 3 chords subtending 2 beta and 3 subtending 120deg - 2 beta; the triangle
//   (O, a, b) with |a| = |b| = 1 and angle phi between them has area sin(phi) / 2 and polar
//   moment about O  J_O = (A / 6)(|a|^2 + |b|^2 + a.b) = sin(phi)(2 + cos phi) / 12;
// - by the 3-fold symmetry the centroid is O, so the polar moment about the centroid is the sum;
// - the distance from O to a chord subtending phi is cos(phi / 2): the inradius is the cosine of
//   half the largest apex angle; the bounding radius is 1.
// The closed forms are themselves cross-checked by a fine polar integration over the ray angle.
#include "core/Error.h"
#include "grains/Shapes.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

namespace granula {
namespace {

constexpr double pi = std::numbers::pi;
constexpr double tol = 1e-12;

double lower_alpha() {
    return 1.0 - std::sqrt(3.0) / 2.0 + 1e-12;
}

const std::vector<double>& study_alphas() {
    static const std::vector<double> a{lower_alpha(), 0.134, 0.2, 0.3, 0.4, 0.5};
    return a;
}

double beta_of(double alpha) {
    return pi / 3.0 - std::acos(1.0 - alpha);
}

/// Apex angles (at the centre) of the chords, CCW from the vertex at angle -beta.
std::vector<double> apex_angles(double alpha) {
    const double b = beta_of(alpha);
    if (alpha == 0.5) return {2.0 * pi / 3.0, 2.0 * pi / 3.0, 2.0 * pi / 3.0};
    return {2.0 * b, 2.0 * pi / 3.0 - 2.0 * b, 2.0 * b, 2.0 * pi / 3.0 - 2.0 * b,
            2.0 * b, 2.0 * pi / 3.0 - 2.0 * b};
}

struct Closed {
    double area, polar, inradius;
};

Closed closed_form(double alpha) {
    const double b = beta_of(alpha);
    const double p = 2.0 * b, q = 2.0 * pi / 3.0 - 2.0 * b;
    Closed c;
    c.area = 1.5 * (std::sin(p) + std::sin(q));
    c.polar = 3.0 * (std::sin(p) * (2.0 + std::cos(p)) + std::sin(q) * (2.0 + std::cos(q))) / 12.0;
    c.inradius = std::cos(0.5 * std::max(p, q));
    return c;
}

struct Integrated {
    double area, cx, cy, polar_about_origin;
};

/// Composite Simpson over the ray angle t of A = int rho^2/2, M = int rho^3/3 (cos, sin),
/// J = int rho^4/4; on the sector of a chord with apex angle phi and mid-angle m,
/// rho(t) = cos(phi/2) / cos(t - m), smooth inside the sector.
Integrated polar_integration(double alpha, int per_sector) {
    Integrated r{0, 0, 0, 0};
    double t0 = (alpha == 0.5) ? 0.0 : -beta_of(alpha);
    for (const double phi : apex_angles(alpha)) {
        const double m = t0 + 0.5 * phi, d = std::cos(0.5 * phi);
        const double h = phi / per_sector;
        for (int k = 0; k <= per_sector; ++k) {
            const double w = (k == 0 || k == per_sector) ? 1.0 : (k % 2 ? 4.0 : 2.0);
            const double t = t0 + k * h;
            const double rho = d / std::cos(t - m);
            const double r2 = rho * rho;
            const double f = w * h / 3.0;
            r.area += f * 0.5 * r2;
            r.cx += f * r2 * rho / 3.0 * std::cos(t);
            r.cy += f * r2 * rho / 3.0 * std::sin(t);
            r.polar_about_origin += f * 0.25 * r2 * r2;
        }
        t0 += phi;
    }
    return r;
}

std::string label(double alpha) {
    return "alpha = " + std::to_string(alpha);
}

TEST(HexagonShape, ClosedFormsAgreeWithFinePolarIntegration) {
    for (const double alpha : study_alphas()) {
        SCOPED_TRACE(label(alpha));
        const Closed c = closed_form(alpha);
        const Integrated n = polar_integration(alpha, 20000);
        EXPECT_NEAR(n.area, c.area, tol);
        EXPECT_NEAR(n.cx, 0.0, tol);
        EXPECT_NEAR(n.cy, 0.0, tol);
        EXPECT_NEAR(n.polar_about_origin, c.polar, tol);
    }
    // The end points: regular hexagon and equilateral triangle of circumradius 1.
    EXPECT_NEAR(closed_form(lower_alpha()).area, 1.5 * std::sqrt(3.0), 1e-11);
    EXPECT_NEAR(closed_form(lower_alpha()).polar, 5.0 * std::sqrt(3.0) / 8.0, 1e-11);
    EXPECT_NEAR(closed_form(0.5).area, 0.75 * std::sqrt(3.0), tol);
    EXPECT_NEAR(closed_form(0.5).polar, 0.75 * std::sqrt(3.0) / 4.0, tol); // A a^2 / 12, a^2 = 3
}

TEST(HexagonShape, AreaPolarMomentAndRadiiMatchClosedForms) {
    for (const double alpha : study_alphas()) {
        SCOPED_TRACE(label(alpha));
        Shapes shapes;
        const int row = shapes.add_hexagon("hex", alpha);
        const ShapeInfo& s = shapes[static_cast<std::size_t>(row)];
        const Closed c = closed_form(alpha);
        EXPECT_EQ(s.name, "hex");
        EXPECT_EQ(shapes.find("hex"), row);
        EXPECT_EQ(s.kind, ShapeKind::polygon);
        EXPECT_DOUBLE_EQ(s.alpha, alpha);
        EXPECT_EQ(s.count, alpha == 0.5 ? 3 : 6);
        EXPECT_NEAR(s.area, c.area, tol);
        EXPECT_NEAR(s.polar_moment, c.polar, tol);
        EXPECT_NEAR(s.inradius, c.inradius, tol);
        EXPECT_NEAR(s.bounding_radius, 1.0, tol);
    }
}

TEST(HexagonShape, VerticesOnTheExCircleAtTheModelAnglesCcwConvexCentred) {
    for (const double alpha : study_alphas()) {
        SCOPED_TRACE(label(alpha));
        Shapes shapes;
        const ShapeInfo& s = shapes[static_cast<std::size_t>(shapes.add_hexagon("hex", alpha))];
        const int n = s.count;
        ASSERT_EQ(n, alpha == 0.5 ? 3 : 6);
        ASSERT_GE(static_cast<int>(shapes.vertex.size()), s.first + n);
        std::vector<Vec2> v(shapes.vertex.begin() + s.first, shapes.vertex.begin() + s.first + n);

        // Expected vertex set of doc/model/shapes.md.
        const double b = beta_of(alpha);
        std::vector<Vec2> want;
        for (int k = 0; k < 3; ++k) {
            const double c = 2.0 * pi * k / 3.0;
            if (n == 3) {
                want.push_back({std::cos(c), std::sin(c)});
            } else {
                want.push_back({std::cos(c - b), std::sin(c - b)});
                want.push_back({std::cos(c + b), std::sin(c + b)});
            }
        }
        for (const Vec2& w : want) {
            double best = 1e300;
            for (const Vec2& p : v) best = std::min(best, norm(p - w));
            EXPECT_NEAR(best, 0.0, tol) << "missing vertex (" << w.x << ", " << w.y << ")";
        }

        // On the unit circle, centroid at the origin, CCW and strictly convex.
        Vec2 sum{};
        double a2 = 0.0;
        for (int k = 0; k < n; ++k) {
            const Vec2 p = v[static_cast<std::size_t>(k)];
            const Vec2 q = v[static_cast<std::size_t>((k + 1) % n)];
            const Vec2 r = v[static_cast<std::size_t>((k + 2) % n)];
            EXPECT_NEAR(norm(p), 1.0, tol);
            EXPECT_GT(cross(q - p, r - q), 1e-3) << "turn at vertex " << k + 1;
            const double c = cross(p, q);
            a2 += c;
            sum += (c / 3.0) * (p + q);
        }
        EXPECT_NEAR(0.5 * a2, closed_form(alpha).area, tol);
        EXPECT_NEAR(sum.x / a2, 0.0, tol);
        EXPECT_NEAR(sum.y / a2, 0.0, tol);

        // Edge arrays: outward unit normal and chord length 2 sin(phi/2) of each edge.
        std::vector<double> lengths;
        for (int k = 0; k < n; ++k) {
            const std::size_t e = static_cast<std::size_t>(s.first + k);
            const Vec2 p = v[static_cast<std::size_t>(k)];
            const Vec2 q = v[static_cast<std::size_t>((k + 1) % n)];
            EXPECT_NEAR(shapes.edge_length[e], norm(q - p), tol);
            EXPECT_NEAR(norm(shapes.edge_normal[e]), 1.0, tol);
            EXPECT_NEAR(dot(shapes.edge_normal[e], q - p), 0.0, tol);
            EXPECT_GT(dot(shapes.edge_normal[e], p + q), 0.0); // outward
            lengths.push_back(shapes.edge_length[e]);
        }
        std::vector<double> expected;
        for (const double phi : apex_angles(alpha)) expected.push_back(2.0 * std::sin(0.5 * phi));
        std::sort(lengths.begin(), lengths.end());
        std::sort(expected.begin(), expected.end());
        for (std::size_t k = 0; k < expected.size(); ++k) EXPECT_NEAR(lengths[k], expected[k], tol);
    }
}

TEST(HexagonShape, AlphaJustBelowHalfIsTheTriangleNotADegenerateHexagon) {
    // Its short edges (2 sin beta ~ 1e-7) are below add_polygon's degenerate-edge limit: the
    // shape must be accepted, as the triangle. The triangle's area is below the near-hexagon's by
    // dA/dalpha (0.5 - alpha) = 3 sqrt(3) (0.5 - alpha) to first order (the long edges move out
    // as the corners are cut on the circle), the polar moment by less: both bounded by 6 (0.5 - a).
    for (const double alpha : {0.5 - 1e-7, 0.5 - 1e-8, 0.5 - 1e-9}) {
        SCOPED_TRACE(label(alpha));
        Shapes shapes;
        const int row = shapes.add_hexagon("near_triangle", alpha);
        const ShapeInfo& s = shapes[static_cast<std::size_t>(row)];
        const Closed c = closed_form(alpha);
        EXPECT_EQ(s.count, 3);
        EXPECT_NEAR(s.area, c.area, 6.0 * (0.5 - alpha));
        EXPECT_LT(s.area, c.area);
        EXPECT_NEAR(s.polar_moment, c.polar, 6.0 * (0.5 - alpha));
    }
}

TEST(HexagonShape, OutOfRangeAlphaIsAnInputErrorNamingTheShape) {
    for (const double alpha : {0.1, 0.6}) {
        SCOPED_TRACE(label(alpha));
        Shapes shapes;
        try {
            shapes.add_hexagon("P.bad", alpha);
            ADD_FAILURE() << "no InputError";
        } catch (const InputError& e) {
            EXPECT_NE(std::string(e.what()).find("P.bad"), std::string::npos) << e.what();
        }
        EXPECT_EQ(shapes.count(), 0u);
        EXPECT_EQ(shapes.find("P.bad"), -1);
    }
}

} // namespace
} // namespace granula
