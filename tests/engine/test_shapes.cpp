// Clump mass properties: the shape table's exact union-of-discs area, centroid and polar moment
// against (a) the closed form for the trimer's area and (b) the I/(m R^2) table, both of
// doc/model/shapes.md, and (c) an independent fine polar integration written here.
// A disc is a clump of one: same numbers as the closed forms of a disc.
#include "core/Error.h"
#include "grains/Shapes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

namespace granula {
namespace {

constexpr double pi = std::numbers::pi;

struct Moments {
    double area, cx, cy, polar_about_origin;
};

/// Area, centroid and polar moment about the origin of a union of discs that all contain the
/// origin (so the union is star-shaped from it): midpoint rule over the ray angle of
/// A = int rho^2/2, M = int rho^3/3 (cos, sin), J = int rho^4/4, rho = the farthest exit point.
Moments polar_integration(const std::vector<Vec2>& c, const std::vector<double>& r, int samples) {
    Moments m{0, 0, 0, 0};
    const double dt = 2.0 * pi / samples;
    for (int k = 0; k < samples; ++k) {
        const double t = (k + 0.5) * dt;
        const Vec2 u{std::cos(t), std::sin(t)};
        double rho = 0.0;
        for (std::size_t d = 0; d < c.size(); ++d) {
            const double uc = dot(u, c[d]);
            rho = std::max(rho, uc + std::sqrt(uc * uc - norm2(c[d]) + r[d] * r[d]));
        }
        const double r2 = rho * rho;
        m.area += 0.5 * r2 * dt;
        m.cx += r2 * rho / 3.0 * u.x * dt;
        m.cy += r2 * rho / 3.0 * u.y * dt;
        m.polar_about_origin += 0.25 * r2 * r2 * dt;
    }
    m.cx /= m.area;
    m.cy /= m.area;
    return m;
}

TEST(ClumpShape, TrimerGeometryFromAlphaMatchesModelClosedForm) {
    for (double alpha : {0.1, 0.2, 0.3, 0.4, 0.5}) {
        const TrimerGeometry g = trimer_geometry(alpha);
        // R1 = d + r = 1 and alpha = (R1 - R2) / R1, R2 = d/2 + sqrt(r^2 - 3 d^2 / 4).
        EXPECT_NEAR(g.d + g.r, 1.0, 1e-15);
        const double r2 = 0.5 * g.d + std::sqrt(g.r * g.r - 0.75 * g.d * g.d);
        EXPECT_NEAR(1.0 - r2, alpha, 1e-14) << "alpha " << alpha;
        EXPECT_NEAR(g.inradius, r2, 1e-15);
    }
    // alpha = 0.5: each disc passes through the centre (r = d).
    EXPECT_NEAR(trimer_geometry(0.5).d, trimer_geometry(0.5).r, 1e-15);
}

TEST(ClumpShape, TrimerAreaAndInertiaAgainstClosedFormsAndTable) {
    // doc/model/shapes.md: nu = A / (pi R1^2) and I / (m R1^2) of the union.
    struct Row {
        double alpha, nu, inertia_ratio;
    };
    const Row table[] = {{0.10, 0.93176, 0.46770},
                         {0.20, 0.86640, 0.44038},
                         {0.30, 0.80561, 0.41862},
                         {0.40, 0.75152, 0.40289},
                         {0.50, 0.70675, 0.39328}};
    for (const Row& row : table) {
        Shapes shapes;
        const ShapeInfo& s = shapes[static_cast<std::size_t>(shapes.add_trimer("t", row.alpha))];
        SCOPED_TRACE("alpha " + std::to_string(row.alpha));
        EXPECT_EQ(s.kind, ShapeKind::clump);
        EXPECT_EQ(s.count, 3);
        EXPECT_NEAR(s.bounding_radius, 1.0, 1e-14);
        // doc/model/shapes.md: A = 3 [ (sqrt3/2) d R2 + r^2 phi ], phi = atan2(sqrt3 R2 / 2, R2 / 2
        // - d).
        const TrimerGeometry g = trimer_geometry(row.alpha);
        const double R2 = g.inradius;
        const double phi = std::atan2(std::sqrt(3.0) * R2 / 2.0, R2 / 2.0 - g.d);
        const double closed = 3.0 * (std::sqrt(3.0) / 2.0 * g.d * R2 + g.r * g.r * phi);
        EXPECT_NEAR(s.area, closed, 1e-12);
        EXPECT_NEAR(s.area / pi, row.nu, 6e-6);
        // Mass m = rho A, inertia I = rho J: I / (m R1^2) = J / A at R1 = 1.
        EXPECT_NEAR(s.polar_moment / s.area, row.inertia_ratio, 6e-6);
        // Far below the sum of the discs' areas (the 38% of doc/model/shapes.md at alpha = 0.3).
        EXPECT_LT(s.area, 3.0 * pi * g.r * g.r - 0.1);
    }
}

TEST(ClumpShape, UnionMomentsEqualFinePolarIntegration) {
    // An asymmetric clump (three unequal discs, all covering the origin): checks the centroid
    // too, and that the stored members are recentred on it.
    const std::vector<Vec2> c{{0.3, 0.1}, {-0.25, 0.2}, {0.05, -0.4}};
    const std::vector<double> r{0.6, 0.45, 0.5};
    const Moments ref = polar_integration(c, r, 400000);
    const AreaMoments m = union_of_discs_moments(c, r);
    EXPECT_NEAR(m.area, ref.area, 1e-9);
    EXPECT_NEAR(m.centroid.x, ref.cx, 1e-9);
    EXPECT_NEAR(m.centroid.y, ref.cy, 1e-9);
    const double polar_ref =
        ref.polar_about_origin - ref.area * (ref.cx * ref.cx + ref.cy * ref.cy);
    EXPECT_NEAR(m.polar_moment, polar_ref, 1e-9);
    // The centroid is not trivially at the origin: the test sees a wrong centroid.
    EXPECT_GT(std::hypot(ref.cx, ref.cy), 0.01);

    Shapes shapes;
    const ShapeInfo& s = shapes[static_cast<std::size_t>(shapes.add_clump("a", c, r))];
    for (int k = 0; k < 3; ++k) {
        const Vec2 moved = shapes.member_centre[static_cast<std::size_t>(s.first + k)];
        EXPECT_NEAR(moved.x, c[k].x - ref.cx, 1e-9);
        EXPECT_NEAR(moved.y, c[k].y - ref.cy, 1e-9);
    }
    EXPECT_NEAR(s.polar_moment, polar_ref, 1e-9);
}

TEST(ClumpShape, TrimerMomentsEqualFinePolarIntegration) {
    const TrimerGeometry g = trimer_geometry(0.3);
    std::vector<Vec2> c;
    for (int k = 0; k < 3; ++k)
        c.push_back({g.d * std::cos(2 * pi * k / 3), g.d * std::sin(2 * pi * k / 3)});
    const Moments ref = polar_integration(c, {g.r, g.r, g.r}, 400000);
    Shapes shapes;
    const ShapeInfo& s = shapes[static_cast<std::size_t>(shapes.add_trimer("t", 0.3))];
    EXPECT_NEAR(s.area, ref.area, 1e-9);
    EXPECT_NEAR(s.polar_moment, ref.polar_about_origin, 1e-9);
}

TEST(ClumpShape, DiscIsAClumpOfOne) {
    Shapes shapes;
    const ShapeInfo disc = shapes[static_cast<std::size_t>(shapes.add_disc("d"))];
    const ShapeInfo one =
        shapes[static_cast<std::size_t>(shapes.add_clump("c", {{0.7, -0.2}}, {1.0}))];
    const ShapeInfo alpha0 = shapes[static_cast<std::size_t>(shapes.add_trimer("t", 0.0))];
    for (const ShapeInfo& s : {disc, one, alpha0}) {
        EXPECT_EQ(s.kind, ShapeKind::disc);
        EXPECT_EQ(s.count, 1);
        EXPECT_NEAR(s.area, pi, 1e-13);
        EXPECT_NEAR(s.polar_moment, pi / 2.0, 1e-13); // I = m R^2 / 2
        EXPECT_NEAR(s.bounding_radius, 1.0, 1e-14);
    }
    // The off-centre single disc is recentred: its member sits at the origin.
    EXPECT_NEAR(norm(shapes.member_centre[static_cast<std::size_t>(one.first)]), 0.0, 1e-13);
}

TEST(ClumpShape, BadAlphaIsAnInputError) {
    Shapes shapes;
    EXPECT_THROW(shapes.add_trimer("t", 0.6), InputError);
    EXPECT_THROW(shapes.add_trimer("t", -0.1), InputError);
    EXPECT_THROW(shapes.add_clump("c", {{0, 0}}, {-1.0}), InputError);
}

} // namespace
} // namespace granula
