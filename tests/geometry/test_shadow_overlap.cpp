// The polygon narrow phase (src/geometry/ShadowOverlap): Moreau's shadow overlap as a global SAT,
// clipping to 1-2 vertex-edge sub-contacts, canonical feature ids, fallback for deep overlaps.
// Reference values are computed here from the vertex coordinates, independently of the code's
// path (SAT choice, clipping); see doc/model/polygon-contact.md.
#include "geometry/ShadowOverlap.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <set>
#include <vector>

using namespace granula;

namespace {

constexpr double pi = std::numbers::pi;

/// A rigid convex polygon: body-frame data (CCW, centroid at the origin) and its world pose.
struct Body {
    std::vector<Vec2> local, local_normal, v, normal;
    std::vector<double> length;
    Vec2 c;
    double theta = 0.0;

    explicit Body(std::vector<Vec2> pts) : local(std::move(pts)) {
        const std::size_t n = local.size();
        for (std::size_t k = 0; k < n; ++k) {
            const Vec2 e = local[(k + 1) % n] - local[k];
            const double len = norm(e);
            length.push_back(len);
            local_normal.push_back({e.y / len, -e.x / len});
        }
        v = local;
        normal = local_normal;
    }
    int size() const { return static_cast<int>(local.size()); }
    Body& place(Vec2 centre, double angle) {
        c = centre;
        theta = angle;
        const double cs = std::cos(angle), sn = std::sin(angle);
        for (std::size_t k = 0; k < local.size(); ++k) {
            v[k] = c + rotate(local[k], cs, sn);
            normal[k] = rotate(local_normal[k], cs, sn);
        }
        return *this;
    }
    PolygonView view() const {
        return PolygonView{v.data(), normal.data(), length.data(), size(), c};
    }
};

Body regular(int n, double radius, double phase = 0.0) {
    std::vector<Vec2> p;
    for (int k = 0; k < n; ++k) {
        const double a = phase + 2.0 * pi * k / n;
        p.push_back({radius * std::cos(a), radius * std::sin(a)});
    }
    return Body(p);
}

/// The study's hexagon (truncated triangle): vertices at 120k +- beta on the unit circle.
Body truncated_triangle(double alpha) {
    const double beta = pi / 3.0 - std::acos(1.0 - alpha);
    std::vector<Vec2> p;
    for (int k = 0; k < 3; ++k) {
        const double a = 2.0 * pi * k / 3.0;
        p.push_back({std::cos(a - beta), std::sin(a - beta)});
        p.push_back({std::cos(a + beta), std::sin(a + beta)});
    }
    return Body(p);
}

Body rectangle(double w, double h) {
    return Body({{-w / 2, -h / 2}, {w / 2, -h / 2}, {w / 2, h / 2}, {-w / 2, h / 2}});
}

/// The regular hexagon with a flat top edge (vertices at 0, 60, ... deg): edge 1 is the top.
Body hexagon() {
    return regular(6, 1.0);
}

struct Result {
    int count = 0;
    ShadowPoint p[4];
};

Result run(const Body& i, const Body& j, double alert = 0.0,
           NormalMode mode = NormalMode::vertex_edge) {
    Result r;
    ShadowState st;
    r.count = collide(i.view(), j.view(), st, alert, mode, r.p);
    return r;
}

/// The SAT penetration depth, brute force over the edge normals of both (the definition).
double depth(const Body& a, const Body& b) {
    double best = -1e300;
    for (int pass = 0; pass < 2; ++pass) {
        const Body& x = pass == 0 ? a : b;
        const Body& y = pass == 0 ? b : a;
        for (int k = 0; k < x.size(); ++k) {
            double m = 1e300;
            for (const Vec2& w : y.v) m = std::min(m, dot(x.normal[k], w - x.v[k]));
            best = std::max(best, m);
        }
    }
    return -best;
}

/// Whether two convex polygons share interior points (independent of the SAT: a vertex of one
/// strictly inside the other, or two edges crossing).
bool intersect(const Body& a, const Body& b) {
    const auto inside = [](const Body& p, Vec2 x) {
        for (int k = 0; k < p.size(); ++k)
            if (dot(p.normal[k], x - p.v[k]) >= 0.0) return false;
        return true;
    };
    for (const Vec2& x : a.v)
        if (inside(b, x)) return true;
    for (const Vec2& x : b.v)
        if (inside(a, x)) return true;
    for (int k = 0; k < a.size(); ++k) {
        const Vec2 p = a.v[k], q = a.v[(k + 1) % a.size()];
        for (int m = 0; m < b.size(); ++m) {
            const Vec2 r = b.v[m], s = b.v[(m + 1) % b.size()];
            const double d1 = cross(q - p, r - p), d2 = cross(q - p, s - p);
            const double d3 = cross(s - r, p - r), d4 = cross(s - r, q - r);
            if (d1 * d2 < 0 && d3 * d4 < 0) return true;
        }
    }
    return false;
}

/// Force and torques of the penalty 1/2 k h^2 (k = 1) on j, and torque on i.
struct Wrench {
    Vec2 f;
    double tau_j = 0, tau_i = 0;
};
Wrench wrench(const Result& r, const Body& i, const Body& j) {
    Wrench w;
    for (int k = 0; k < r.count; ++k) {
        const ShadowPoint& p = r.p[k];
        if (!(p.h > 0)) continue;
        const Vec2 f = p.h * p.n;
        w.f += f;
        w.tau_j += cross(p.x - j.c, f);
        w.tau_i -= cross(p.x - i.c, f);
    }
    return w;
}
double energy(const Result& r) {
    double u = 0;
    for (int k = 0; k < r.count; ++k)
        if (r.p[k].h > 0) u += 0.5 * r.p[k].h * r.p[k].h;
    return u;
}
std::multiset<std::uint32_t> ids(const Result& r, bool positive_only = false) {
    std::multiset<std::uint32_t> s;
    for (int k = 0; k < r.count; ++k)
        if (!positive_only || r.p[k].h > 0) s.insert(r.p[k].id);
    return s;
}
int positive(const Result& r) {
    int n = 0;
    for (int k = 0; k < r.count; ++k) n += r.p[k].h > 0 ? 1 : 0;
    return n;
}
const ShadowPoint* find_id(const Result& r, std::uint32_t id) {
    for (int k = 0; k < r.count; ++k)
        if (r.p[k].id == id) return &r.p[k];
    return nullptr;
}

/// A random pair of shapes from the families the code meets, overlapping by about `target` (its
/// SAT depth), at random orientations and a random direction between the centres.
struct Pair {
    Body i, j;
};
Body random_shape(std::mt19937_64& rng) {
    std::uniform_int_distribution<int> pick(0, 5);
    switch (pick(rng)) {
    case 0:
        return regular(6, 1.0);
    case 1:
        return truncated_triangle(0.3);
    case 2:
        return truncated_triangle(0.45);
    case 3:
        return regular(4, 1.0);
    case 4:
        return rectangle(2.0, 0.25);
    default:
        return regular(3, 0.7);
    }
}
Pair random_pair(std::mt19937_64& rng, double target, bool mixed = true) {
    std::uniform_real_distribution<double> u(0.0, 1.0);
    Pair p{mixed ? random_shape(rng) : hexagon(), mixed ? random_shape(rng) : hexagon()};
    const double ti = 2 * pi * u(rng), tj = 2 * pi * u(rng), dir = 2 * pi * u(rng);
    const Vec2 e{std::cos(dir), std::sin(dir)};
    const Vec2 ci{4 * u(rng) - 2, 4 * u(rng) - 2};
    p.i.place(ci, ti);
    // Bisection on the distance between centres: depth(far) < 0 < depth(0) - target.
    double lo = 0.0, hi = 4.0;
    for (int it = 0; it < 80; ++it) {
        const double mid = 0.5 * (lo + hi);
        p.j.place(ci + mid * e, tj);
        (depth(p.i, p.j) > target ? lo : hi) = mid;
    }
    p.j.place(ci + lo * e, tj);
    return p;
}

void expect_near_vec(Vec2 a, Vec2 b, double tol) {
    EXPECT_NEAR(a.x, b.x, tol);
    EXPECT_NEAR(a.y, b.y, tol);
}

} // namespace

// --- Feature ids
// ----------------------------------------------------------------------------------

TEST(ShadowOverlap, FeatureIdsEncodeBothSides) {
    const std::uint32_t id = feature_pair(edge_feature(3), vertex_feature(5));
    EXPECT_TRUE(feature_is_edge(feature_on_i(id)));
    EXPECT_FALSE(feature_is_edge(feature_on_j(id)));
    EXPECT_EQ(feature_index(feature_on_i(id)), 3);
    EXPECT_EQ(feature_index(feature_on_j(id)), 5);
    EXPECT_EQ(swapped_feature_pair(id), feature_pair(vertex_feature(5), edge_feature(3)));
    EXPECT_EQ(swapped_feature_pair(swapped_feature_pair(id)), id);
    EXPECT_NE(feature_pair(vertex_feature(1), edge_feature(2)),
              feature_pair(edge_feature(1), vertex_feature(2)));
}

// --- Flat stacks: exactly two points
// ----------------------------------------------------------------

// A regular hexagon resting flat on another, the stack aligned exactly and then tilted as a
// whole: the corners coincide, so each end is ambiguous to round-off. The inclusive side tests
// must give exactly 2 points, both at the overlap h0.
TEST(ShadowOverlap, AlignedHexagonStackGivesTwoEqualPointsAtAnyTilt) {
    const double h0 = 1e-3, lever = std::sqrt(3.0) - h0;
    for (double tilt : {0.0, 1e-9, 1e-8, 1e-7, 1e-6, 1e-5, 1e-4, 0.3, -1e-6, 2.0}) {
        Body i = hexagon(), j = hexagon();
        const Vec2 up{-std::sin(tilt), std::cos(tilt)};
        i.place({0.3, -0.2}, tilt);
        j.place(Vec2{0.3, -0.2} + lever * up, tilt);
        for (NormalMode mode : {NormalMode::vertex_edge, NormalMode::common}) {
            const Result r = run(i, j, 0.0, mode);
            ASSERT_EQ(r.count, 2) << "tilt " << tilt;
            for (int k = 0; k < 2; ++k) {
                EXPECT_NEAR(r.p[k].h, h0, 1e-14) << "tilt " << tilt;
                expect_near_vec(r.p[k].n, up, 1e-14);
                EXPECT_EQ(r.p[k].type, ContactType::edge_edge);
                EXPECT_FALSE(r.p[k].fallback);
            }
            // The two points sit at the two ends of the common edge, mid-overlap.
            const double span = norm(r.p[0].x - r.p[1].x);
            EXPECT_NEAR(span, 1.0, 1e-13);
            EXPECT_NEAR(dot(r.p[0].x - i.c, up), std::sqrt(3.0) / 2 - h0 / 2, 1e-13);
        }
    }
}

// The upper hexagon tilted relative to the lower one by delta (1e-9 ... 1e-4) about its centre,
// shifted by 0.1 so that each end of the common segment is unambiguous: the left end is j's
// corner on i's top edge, the right end is i's corner on j's bottom edge. h follows from the
// vertex coordinates.
TEST(ShadowOverlap, TiltedHexagonOnHexagonGivesTwoPointsWithExactOverlaps) {
    const double h0 = 1e-3, s3 = std::sqrt(3.0);
    for (double delta : {1e-9, 1e-8, 1e-7, 1e-6, 1e-5, 1e-4, -1e-9, -1e-6, -1e-4}) {
        Body i = hexagon(), j = hexagon();
        i.place({0, 0}, 0.0);
        j.place({0.1, s3 - h0}, delta);
        // j's bottom edge is its edge 4 (vertex 4 at 240 deg -> vertex 5 at 300 deg).
        const Vec2 j4 = j.v[4];
        const Vec2 nj{std::sin(delta), -std::cos(delta)};
        const double h_left = s3 / 2 - j4.y;                    // j's vertex 4 under i's edge 1
        const double h_right = dot(nj, j4 - Vec2{0.5, s3 / 2}); // i's vertex 1 behind j's edge 4
        const Result r = run(i, j);
        ASSERT_EQ(r.count, 2) << "delta " << delta;
        const ShadowPoint* left = find_id(r, feature_pair(edge_feature(1), vertex_feature(4)));
        const ShadowPoint* right = find_id(r, feature_pair(vertex_feature(1), edge_feature(4)));
        ASSERT_NE(left, nullptr) << "delta " << delta;
        ASSERT_NE(right, nullptr) << "delta " << delta;
        EXPECT_NEAR(left->h, h_left, 1e-15);
        EXPECT_NEAR(right->h, h_right, 1e-15);
        EXPECT_NEAR(left->h, h0 - s3 / 2 * (1 - std::cos(delta)) + 0.5 * std::sin(delta), 1e-15);
        expect_near_vec(left->n, {0, 1}, 1e-15);
        expect_near_vec(right->n, -nj, 1e-15);
        EXPECT_EQ(left->type, ContactType::edge_edge);
        // Mode A: one common normal (the reference edge's) for both ends.
        const Result a = run(i, j, 0.0, NormalMode::common);
        ASSERT_EQ(a.count, 2);
        expect_near_vec(a.p[0].n, a.p[1].n, 1e-15);
        // Its clipped end is measured along i's normal at the incident edge: same to O(h delta).
        EXPECT_NEAR(a.p[0].h + a.p[1].h, h_left + h_right, 1e-3 * std::abs(delta) + 1e-15);
        EXPECT_NE(find_id(a, left->id), nullptr);
        EXPECT_NE(find_id(a, right->id), nullptr);
        EXPECT_LE(std::abs(cross(a.p[0].n, {0, 1})), std::abs(delta) * (1 + 1e-9) + 1e-15);
        EXPECT_GT(a.p[0].n.y, 0.0);
    }
}

// A square (side sqrt 2) standing on a corner on a hexagon's top edge: 1 point, exact depth.
TEST(ShadowOverlap, SquareCornerOnEdgeGivesOnePointWithExactDepth) {
    const double h0 = 2.5e-3, top = std::sqrt(3.0) / 2;
    for (double eps : {0.0, 1e-6, 0.05, -0.2}) {
        Body i = hexagon(), j = regular(4, 1.0, pi / 4);
        i.place({0, 0}, 0.0);
        j.place({0.17, top + std::cos(eps) - h0}, pi / 4 + eps); // vertex 2 points down
        const double h = top - (j.c.y - std::cos(eps));
        EXPECT_NEAR(h, h0, 1e-15);
        for (NormalMode mode : {NormalMode::vertex_edge, NormalMode::common}) {
            const Result r = run(i, j, 0.0, mode);
            ASSERT_EQ(r.count, 1) << "eps " << eps;
            EXPECT_NEAR(r.p[0].h, h, 1e-15);
            EXPECT_EQ(r.p[0].id, feature_pair(edge_feature(1), vertex_feature(2)));
            expect_near_vec(r.p[0].n, {0, 1}, 1e-15);
            expect_near_vec(r.p[0].x, j.v[2] + Vec2{0, h / 2}, 1e-15);
            EXPECT_EQ(r.p[0].type, ContactType::corner_edge);
        }
        // With an alert distance the neighbouring corners stay absent (far above the edge)...
        EXPECT_EQ(run(i, j, 0.01).count, 1);
        // ... and i, j swapped: same point, normal reversed, id swapped.
        const Result s = run(j, i);
        ASSERT_EQ(s.count, 1);
        EXPECT_EQ(s.p[0].id, feature_pair(vertex_feature(2), edge_feature(1)));
        expect_near_vec(s.p[0].n, {0, -1}, 1e-15);
    }
}

// --- Separation, alert distance, cached axis, hysteresis
// ---------------------------------------------

TEST(ShadowOverlap, SeparatedPairsCacheTheirAxisAndAlertPointsCarryNoForce) {
    const double s3 = std::sqrt(3.0);
    Body i = hexagon(), j = hexagon();
    i.place({0, 0}, 0.0);
    j.place({0.05, s3 + 0.004}, 0.0); // gap 0.004
    ShadowState st;
    ShadowPoint out[4];
    EXPECT_EQ(collide(i.view(), j.view(), st, 0.001, NormalMode::vertex_edge, out), 0);
    EXPECT_GE(st.sep_body, 0);
    // Within the alert distance: both ends exist with h = -gap and type CE (no force yet).
    const int n = collide(i.view(), j.view(), st, 0.01, NormalMode::vertex_edge, out);
    ASSERT_EQ(n, 2);
    for (int k = 0; k < n; ++k) {
        EXPECT_NEAR(out[k].h, -0.004, 1e-15);
        EXPECT_EQ(out[k].type, ContactType::corner_edge);
    }
    EXPECT_EQ(st.sep_body, -1);
    // The cached axis must not hide a contact once the pair has moved into overlap.
    ShadowState st2;
    EXPECT_EQ(collide(i.view(), j.view(), st2, 0.0, NormalMode::vertex_edge, out), 0);
    j.place({0.05, s3 - 0.002}, 0.0);
    EXPECT_EQ(collide(i.view(), j.view(), st2, 0.0, NormalMode::vertex_edge, out), 2);
    EXPECT_NEAR(out[0].h, 0.002, 1e-15);
}

// Nearly parallel edges: the best axis alternates between i and j at every call. With the
// hysteresis the reference stays put; without it, it flips. In Mode B' the points are the same
// either way (same ids, h to round-off).
TEST(ShadowOverlap, HysteresisKeepsTheReferenceOfNearlyParallelEdges) {
    const double s3 = std::sqrt(3.0);
    Body i = hexagon(), j = hexagon();
    i.place({0, 0}, 0.0);
    ShadowState keep, flip;
    int flips_keep = 0, flips_free = 0, last_keep = -1, last_free = -1;
    std::multiset<std::uint32_t> first_ids;
    for (int step = 0; step < 40; ++step) {
        const double delta = (step % 2 ? 1.0 : -1.0) * 1e-10;
        j.place({0.1, s3 - 1e-3}, delta);
        ShadowPoint a[4], b[4];
        const int na = collide(i.view(), j.view(), keep, 0.0, NormalMode::vertex_edge, a);
        const int nb = collide(i.view(), j.view(), flip, 0.0, NormalMode::vertex_edge, b, 0.0);
        ASSERT_EQ(na, 2);
        ASSERT_EQ(nb, 2);
        if (last_keep >= 0 && keep.ref_body != last_keep) ++flips_keep;
        if (last_free >= 0 && flip.ref_body != last_free) ++flips_free;
        last_keep = keep.ref_body;
        last_free = flip.ref_body;
        Result ra, rb;
        ra.count = na;
        rb.count = nb;
        std::copy(a, a + 4, ra.p);
        std::copy(b, b + 4, rb.p);
        EXPECT_EQ(ids(ra), ids(rb));
        if (step == 0) first_ids = ids(ra);
        EXPECT_EQ(ids(ra), first_ids);
        for (int k = 0; k < 2; ++k) {
            const ShadowPoint* q = find_id(rb, a[k].id);
            ASSERT_NE(q, nullptr);
            EXPECT_NEAR(q->h, a[k].h, 1e-15);
        }
    }
    EXPECT_EQ(flips_keep, 0);
    EXPECT_GT(flips_free, 30);
}

// --- Symmetries
// -------------------------------------------------------------------------------------

// Swapping i and j: the same points (x, h), normals reversed, ids exchanged (re-canonicalised).
TEST(ShadowOverlap, SwappingIAndJReversesNormalsAndSwapsIds) {
    std::mt19937_64 rng(12345);
    for (int trial = 0; trial < 2000; ++trial) {
        const double target = trial % 3 == 0 ? 0.2 : 0.01;
        const Pair p = random_pair(rng, target);
        for (NormalMode mode : {NormalMode::vertex_edge, NormalMode::common}) {
            const Result a = run(p.i, p.j, 0.02, mode), b = run(p.j, p.i, 0.02, mode);
            ASSERT_EQ(a.count, b.count) << "trial " << trial;
            ASSERT_GE(positive(a), 1) << "trial " << trial;
            for (int k = 0; k < a.count; ++k) {
                const ShadowPoint* q = find_id(b, swapped_feature_pair(a.p[k].id));
                ASSERT_NE(q, nullptr) << "trial " << trial;
                EXPECT_NEAR(q->h, a.p[k].h, 1e-14);
                expect_near_vec(q->x, a.p[k].x, 1e-14);
                expect_near_vec(q->n, -a.p[k].n, 1e-15);
                EXPECT_EQ(q->type, a.p[k].type);
            }
        }
    }
}

// A rigid motion of the pair moves the points and turns the normals with it; h, ids unchanged.
TEST(ShadowOverlap, RigidMotionTransformsPointsExactly) {
    std::mt19937_64 rng(777);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (int trial = 0; trial < 2000; ++trial) {
        Pair p = random_pair(rng, trial % 4 == 0 ? 0.1 : 0.005);
        const Result a = run(p.i, p.j, 0.01);
        const double phi = pi * u(rng);
        const Vec2 shift{10 * u(rng), 10 * u(rng)};
        const double cs = std::cos(phi), sn = std::sin(phi);
        const auto move = [&](Vec2 x) { return rotate(x, cs, sn) + shift; };
        p.i.place(move(p.i.c), p.i.theta + phi);
        p.j.place(move(p.j.c), p.j.theta + phi);
        const Result b = run(p.i, p.j, 0.01);
        ASSERT_EQ(a.count, b.count) << "trial " << trial;
        for (int k = 0; k < a.count; ++k) {
            const ShadowPoint* q = find_id(b, a.p[k].id);
            ASSERT_NE(q, nullptr) << "trial " << trial;
            EXPECT_NEAR(q->h, a.p[k].h, 1e-12);
            expect_near_vec(q->x, move(a.p[k].x), 1e-12);
            expect_near_vec(q->n, rotate(a.p[k].n, cs, sn), 1e-12);
        }
    }
}

// Random regular-hexagon pairs in edge-edge contact (nearly parallel edges, where the reference
// can switch): forcing the reference onto the incident edge gives the same force-bearing points
// (ids, h, n, x) in Mode B'. This is what keeps the springs of
// a pair whose reference switches. Excluded: ends where the corners of the two edges are aligned
// to within the overlap (each corner inside the other edge's extent); there the two descriptions
// are both valid, differ by O(h) in position, and the caller's position fallback keeps the spring.
TEST(ShadowOverlap, RegularHexagonIdsAreStableUnderReferenceSwitch) {
    std::mt19937_64 rng(4242);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    int compared = 0, ambiguous = 0, edge_edge = 0;
    for (int trial = 0; trial < 4000; ++trial) {
        // Two hexagons face to face: j turned by a random multiple of 60 deg plus a small delta,
        // offset sideways along the common edge, pressed to the target depth.
        const double target = trial % 2 ? 0.002 : 0.02;
        Pair p{hexagon(), hexagon()};
        const double ti = 2 * pi * u(rng), delta = (2 * u(rng) - 1) * 3 * target;
        const double tj = ti + pi / 3 * std::floor(6 * u(rng)) + delta;
        const double face = ti + pi / 6 + pi / 3 * std::floor(6 * u(rng)); // an edge normal of i
        const Vec2 nf{std::cos(face), std::sin(face)}, side = perp(nf);
        const double offset = 1.8 * u(rng) - 0.9;
        p.i.place({0, 0}, ti);
        double lo = 0.0, hi = 4.0;
        for (int it = 0; it < 80; ++it) {
            const double mid = 0.5 * (lo + hi);
            p.j.place(mid * nf + offset * side, tj);
            (depth(p.i, p.j) > target ? lo : hi) = mid;
        }
        p.j.place(lo * nf + offset * side, tj);
        ShadowState natural;
        ShadowPoint a[4];
        const int na = collide(p.i.view(), p.j.view(), natural, 0.0, NormalMode::vertex_edge, a);
        ASSERT_GE(na, 1);
        // The incident edge: the other polygon's edge most anti-parallel to the reference normal.
        const Body& ref = natural.ref_body == 0 ? p.i : p.j;
        const Body& inc = natural.ref_body == 0 ? p.j : p.i;
        const int k = natural.ref_edge;
        const Vec2 n = ref.normal[k];
        int e = 0;
        for (int m = 1; m < inc.size(); ++m)
            if (dot(n, inc.normal[m]) < dot(n, inc.normal[e])) e = m;
        Result ra;
        ra.count = na;
        std::copy(a, a + 4, ra.p);
        if (positive(ra) != 2) continue;
        ++edge_edge;
        // Ambiguous ends: a corner of each edge inside the other edge's extent, at the same end.
        const auto coord = [](const Body& b, int edge, Vec2 x) {
            return dot(perp(b.normal[edge]), x - b.v[edge]) / b.length[edge];
        };
        const Vec2 ka = ref.v[k], kb = ref.v[(k + 1) % ref.size()];
        const Vec2 ep = inc.v[e], eq = inc.v[(e + 1) % inc.size()];
        const auto in = [](double c) { return c >= 0.0 && c <= 1.0; };
        // The incident edge runs against the reference edge: q is at a's end, p at b's end.
        if ((in(coord(ref, k, eq)) && in(coord(inc, e, ka))) ||
            (in(coord(ref, k, ep)) && in(coord(inc, e, kb)))) {
            ++ambiguous;
            continue;
        }
        ShadowState forced = natural;
        forced.ref_body = static_cast<std::int8_t>(1 - natural.ref_body);
        forced.ref_edge = static_cast<std::int16_t>(e);
        Result rb;
        rb.count = collide(p.i.view(), p.j.view(), forced, 0.0, NormalMode::vertex_edge, rb.p, 1e9);
        ASSERT_EQ(forced.ref_body, 1 - natural.ref_body);
        ASSERT_EQ(ids(ra, true), ids(rb, true)) << "trial " << trial;
        for (int m = 0; m < na; ++m) {
            if (!(a[m].h > 0)) continue;
            const ShadowPoint* q = find_id(rb, a[m].id);
            EXPECT_NEAR(q->h, a[m].h, 1e-15);
            expect_near_vec(q->n, a[m].n, 1e-15);
            expect_near_vec(q->x, a[m].x, 1e-15);
        }
        ++compared;
    }
    EXPECT_GT(compared, 300) << edge_edge << " edge-edge, " << ambiguous << " ambiguous";
    EXPECT_LT(ambiguous, compared / 10);
}

// --- Energy consistency of Mode B'
// ----------------------------------------------------------------

// Force and torques from 1/2 sum h_k^2 (k = 1) are minus its gradient: finite differences in the
// translation and rotation of j (and rotation of i) agree to 1e-6 relative. A configuration is
// skipped only if its point set changes inside the finite-difference stencil.
TEST(ShadowOverlap, ModeBPrimeForcesAreTheGradientOfThePotential) {
    std::mt19937_64 rng(2024);
    const double step = 1e-6;
    int checked = 0, skipped = 0;
    for (int trial = 0; trial < 3000; ++trial) {
        Pair p = random_pair(rng, trial % 3 == 0 ? 0.05 : 0.01);
        const Result r0 = run(p.i, p.j);
        const Wrench w = wrench(r0, p.i, p.j);
        const auto set0 = ids(r0, true);
        const Vec2 ci = p.i.c, cj = p.j.c;
        const double ti = p.i.theta, tj = p.j.theta;
        bool same = true;
        const auto U = [&](Vec2 dj, double dtj, double dti) {
            p.i.place(ci, ti + dti);
            p.j.place(cj + dj, tj + dtj);
            const Result r = run(p.i, p.j);
            same = same && ids(r, true) == set0;
            return energy(r);
        };
        const double fx = -(U({step, 0}, 0, 0) - U({-step, 0}, 0, 0)) / (2 * step);
        const double fy = -(U({0, step}, 0, 0) - U({0, -step}, 0, 0)) / (2 * step);
        const double tj_fd = -(U({}, step, 0) - U({}, -step, 0)) / (2 * step);
        const double ti_fd = -(U({}, 0, step) - U({}, 0, -step)) / (2 * step);
        p.i.place(ci, ti);
        p.j.place(cj, tj);
        if (!same) {
            ++skipped;
            continue;
        }
        const double scale = norm(w.f);
        ASSERT_GT(scale, 0.0);
        EXPECT_NEAR(fx, w.f.x, 1e-6 * scale) << "trial " << trial;
        EXPECT_NEAR(fy, w.f.y, 1e-6 * scale) << "trial " << trial;
        EXPECT_NEAR(tj_fd, w.tau_j, 1e-6 * 3 * scale) << "trial " << trial;
        EXPECT_NEAR(ti_fd, w.tau_i, 1e-6 * 3 * scale) << "trial " << trial;
        ++checked;
    }
    EXPECT_LT(skipped, 30);
    EXPECT_GT(checked, 2900);
}

// The same check has teeth: Mode A's clipped end is not a gradient. For a crossed-corner EE (two
// squares whose edges meet at 3.6 deg, each one's corner inside the other) the Mode A force
// misses a tangential part ~ h tan(delta); Mode B' is exact there.
TEST(ShadowOverlap, ModeAIsNotAGradientAtCrossedCorners) {
    const double delta = 3.6 * pi / 180, step = 1e-7, half = std::sqrt(0.5);
    // i: square with its top edge at y = sqrt(1/2); j: the same square turned by delta, its
    // bottom-left corner (vertex 2) put 0.02 left of and 0.003 below i's top-right corner.
    Body i = regular(4, 1.0, pi / 4), j = regular(4, 1.0, pi / 4);
    i.place({0, 0}, 0.0);
    const Vec2 target{half - 0.02, half - 0.003};
    const Vec2 cj = target - rotate(j.local[2], std::cos(delta), std::sin(delta));
    j.place(cj, delta);
    for (NormalMode mode : {NormalMode::vertex_edge, NormalMode::common}) {
        const Result r = run(i, j, 0.0, mode);
        ASSERT_EQ(positive(r), 2);
        EXPECT_NE(find_id(r, feature_pair(edge_feature(0), vertex_feature(2))), nullptr);
        EXPECT_NE(find_id(r, feature_pair(vertex_feature(0), edge_feature(2))), nullptr);
        const Wrench w = wrench(r, i, j);
        const auto U = [&](Vec2 dj, double dth) {
            j.place(cj + dj, delta + dth);
            const double e = energy(run(i, j, 0.0, mode));
            j.place(cj, delta);
            return e;
        };
        const double fx = -(U({step, 0}, 0) - U({-step, 0}, 0)) / (2 * step);
        const double fy = -(U({0, step}, 0) - U({0, -step}, 0)) / (2 * step);
        const double tau = -(U({}, step) - U({}, -step)) / (2 * step);
        const double err = std::hypot(fx - w.f.x, fy - w.f.y) / norm(w.f);
        const double err_tau = std::abs(tau - w.tau_j) / (norm(w.f) * 1.0);
        if (mode == NormalMode::vertex_edge) {
            EXPECT_LT(err, 1e-7);
            EXPECT_LT(err_tau, 1e-7);
        } else {
            EXPECT_GT(std::max(err, err_tau), 0.01);
        }
    }
}

// --- Continuity
// -------------------------------------------------------------------------------------

namespace {
struct SweepJumps {
    double df = 0, dtau = 0;
    int ce = 0, ee = 0, ref_switches = 0;
};
/// Largest change of the force and torque on j between consecutive poses of a sweep.
template <class Pose>
SweepJumps sweep(Body& i, Body& j, int steps, Pose pose, double alert, bool persistent) {
    SweepJumps s;
    ShadowState st;
    Wrench last;
    int last_ref = -1;
    for (int k = 0; k <= steps; ++k) {
        pose(k, i, j);
        if (!persistent) st.reset();
        Result r;
        r.count = collide(i.view(), j.view(), st, alert, NormalMode::vertex_edge, r.p);
        EXPECT_GE(positive(r), 1);
        const Wrench w = wrench(r, i, j);
        if (positive(r) == 1) ++s.ce;
        if (positive(r) == 2) ++s.ee;
        if (last_ref >= 0 && st.ref_body != last_ref) ++s.ref_switches;
        last_ref = st.ref_body;
        if (k > 0) {
            s.df = std::max(s.df, norm(w.f - last.f));
            s.dtau = std::max(s.dtau, std::abs(w.tau_j - last.tau_j));
        }
        last = w;
    }
    return s;
}
} // namespace

// A square (side sqrt 2) rocking on a hexagon's top edge at constant penetration h0 of its lowest
// corner, from -10 deg through flat to +10 deg: CE -> EE -> CE. The force k sum h n must not jump
// by more than k x (change of h per step) ~ side x dtheta at the switches.
TEST(ShadowOverlap, ForceIsContinuousThroughRocking) {
    const double h0 = 1e-3, top = 1.5 * std::sqrt(3.0), side = std::sqrt(2.0);
    const int steps = 20000;
    const double range = 10 * pi / 180, dtheta = 2 * range / steps;
    for (double alert : {0.0, 0.01}) {
        for (bool persistent : {false, true}) {
            Body i = regular(6, 3.0), j = regular(4, 1.0, pi / 4); // floor edge: length 3
            const auto pose = [&](int k, Body& a, Body& b) {
                const double th = -range + k * dtheta;
                a.place({0, -top}, 0.0);
                b.place({0.1, 0}, th);
                double low = 1e300;
                for (const Vec2& v : b.v) low = std::min(low, v.y);
                b.place({0.1, -h0 - low}, th);
            };
            const SweepJumps s = sweep(i, j, steps, pose, alert, persistent);
            EXPECT_GT(s.ce, 1000);
            EXPECT_GT(s.ee, 10);
            EXPECT_LT(s.df, 2.0 * side * dtheta);
            EXPECT_LT(s.dtau, 2.0 * side * dtheta);
        }
    }
}

// Two hexagons pressed together (centre distance sqrt3 - h0, offset 0.1), j turning through the
// parallel configuration: CE -> EE -> CE, and the reference passes from j's edge to i's edge at
// 0 deg. The force and torque stay continuous through the switch.
TEST(ShadowOverlap, ForceIsContinuousThroughAReferenceSwitch) {
    const double h0 = 1e-3, s3 = std::sqrt(3.0);
    const int steps = 20000;
    const double range = 0.01, dtheta = 2 * range / steps;
    for (bool persistent : {false, true}) {
        Body i = hexagon(), j = hexagon();
        const auto pose = [&](int k, Body& a, Body& b) {
            a.place({0, 0}, 0.0);
            b.place({0.1, s3 - h0}, -range + k * dtheta);
        };
        const SweepJumps s = sweep(i, j, steps, pose, 0.0, persistent);
        EXPECT_GE(s.ref_switches, 1);
        EXPECT_GT(s.ce, 1000);
        EXPECT_GT(s.ee, 1000);
        EXPECT_LT(s.df, 2.0 * dtheta);
        EXPECT_LT(s.dtau, 2.0 * dtheta);
    }
}

// --- Deep overlaps and degenerate cases ----------------------------------------------------------

// A small square entirely inside a hexagon, near its top edge: SAT picks that edge, both corners
// of the square's bottom edge are inside its extent: EE with the depth of the bottom edge.
TEST(ShadowOverlap, PolygonInsideAnotherGetsAFiniteRepulsiveContact) {
    Body i = hexagon(), j = rectangle(0.2, 0.2);
    i.place({0, 0}, 0.0);
    j.place({0.05, 0.6}, 0.0);
    const Result r = run(i, j);
    ASSERT_EQ(r.count, 2);
    for (int k = 0; k < 2; ++k) {
        EXPECT_NEAR(r.p[k].h, std::sqrt(3.0) / 2 - 0.5, 1e-15);
        expect_near_vec(r.p[k].n, {0, 1}, 1e-15);
    }
    // Nearly inside, turned: still a finite push of j out through the nearest edge.
    for (double th : {0.1, 0.5, pi / 4}) {
        j.place({0.05, 0.6}, th);
        const Result s = run(i, j);
        ASSERT_GE(positive(s), 1);
        const Wrench w = wrench(s, i, j);
        EXPECT_TRUE(std::isfinite(w.f.x) && std::isfinite(w.f.y));
        EXPECT_GT(w.f.y, 0.1);
        EXPECT_NEAR(w.f.x, 0.0, 1e-12);
    }
}

// Random deep overlaps of all the shape families: whenever the polygons share interior points
// (tested independently), there is a finite contact pushing them apart, with 1-3 points.
TEST(ShadowOverlap, DeepOverlapNeverReturnsNoContact) {
    std::mt19937_64 rng(99);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    int fallbacks = 0, overlapping = 0;
    for (int trial = 0; trial < 20000; ++trial) {
        Body i = random_shape(rng), j = random_shape(rng);
        i.place({0, 0}, 2 * pi * u(rng));
        j.place({3 * u(rng) - 1.5, 3 * u(rng) - 1.5}, 2 * pi * u(rng));
        const Result r = run(i, j);
        if (!intersect(i, j)) {
            EXPECT_EQ(positive(r), 0);
            continue;
        }
        ++overlapping;
        ASSERT_GE(positive(r), 1) << "trial " << trial;
        ASSERT_LE(r.count, 3);
        for (int k = 0; k < r.count; ++k) {
            EXPECT_TRUE(std::isfinite(r.p[k].h) && std::isfinite(r.p[k].x.x) &&
                        std::isfinite(r.p[k].x.y));
            EXPECT_NEAR(norm(r.p[k].n), 1.0, 1e-14);
            EXPECT_LE(r.p[k].h, depth(i, j) * (1 + 1e-12) + 2.0);
            fallbacks += r.p[k].fallback ? 1 : 0;
        }
        // The total force separates the centres (or is at least not attracting them much).
        const Wrench w = wrench(r, i, j);
        EXPECT_GT(norm(w.f), 0.0);
    }
    EXPECT_GT(overlapping, 5000);
    // With the SAT's own axis the clipped segment always had a penetrating end (0 fallbacks in
    // these 20000 pairs, and in 464,000 overlapping pairs of a wider search): the fallback is a
    // safety net, exercised by the next test.
    EXPECT_EQ(fallbacks, 0);
}

// The fallback path: a reference edge whose incident edge's shadow misses it (forced here through
// the hysteresis onto i's bottom edge while the square sits off to the side) gives one point at
// the incident polygon's deepest vertex, flagged, never "no contact".
TEST(ShadowOverlap, FallbackGivesTheDeepestVertex) {
    Body i = hexagon(), j = rectangle(0.2, 0.2);
    i.place({0, 0}, 0.0);
    j.place({0.7, 0.0}, 0.0);
    ShadowState st;
    st.ref_body = 0;
    st.ref_edge = 4; // bottom edge, y = -sqrt3/2, x in [-0.5, 0.5]
    ShadowPoint out[4];
    const int n = collide(i.view(), j.view(), st, 0.0, NormalMode::vertex_edge, out, 1e9);
    ASSERT_EQ(n, 1);
    EXPECT_TRUE(out[0].fallback);
    EXPECT_NEAR(out[0].h, 0.1 + std::sqrt(3.0) / 2, 1e-15);
    expect_near_vec(out[0].n, {0, -1}, 1e-15);
    EXPECT_EQ(feature_on_i(out[0].id), edge_feature(4));
    EXPECT_EQ(out[0].type, ContactType::corner_edge);
    // Its deepest vertex is one of the square's top corners (2 or 3).
    const int v = feature_index(feature_on_j(out[0].id));
    EXPECT_TRUE(v == 2 || v == 3);
}

// Corner exactly on corner (measure zero): finite output, no NaN, at most a zero-force point.
TEST(ShadowOverlap, CornerToCornerGivesNoNaN) {
    for (double gap : {0.0, 1e-12, -1e-12, -1e-4}) {
        Body i = regular(4, 1.0, 0.0), j = regular(4, 1.0, 0.0); // corners at 0, 90, ...
        i.place({0, 0}, 0.0);
        j.place({2.0 + gap, 0.0}, 0.0); // i's corner 0 touches j's corner 2
        const Result r = run(i, j, 0.01);
        for (int k = 0; k < r.count; ++k) {
            EXPECT_TRUE(std::isfinite(r.p[k].h));
            EXPECT_TRUE(std::isfinite(r.p[k].n.x) && std::isfinite(r.p[k].n.y));
            EXPECT_NEAR(norm(r.p[k].n), 1.0, 1e-14);
        }
        if (gap < 0) {
            EXPECT_GE(positive(r), 1);
        } else {
            EXPECT_EQ(positive(r), 0);
        }
    }
}

// --- Walls
// -------------------------------------------------------------------------------------------

TEST(ShadowOverlap, WallFlatFaceGivesTwoPointsAndCornerOne) {
    const Vec2 wall_point{0.0, -1.0}, up{0.0, 1.0};
    Body b = hexagon();
    ShadowPoint out[4];
    // Flat: hexagon edge 4 (bottom, y = -sqrt3/2) pressed 1e-3 into the floor y = -1.
    b.place({0.3, -1.0 + std::sqrt(3.0) / 2 - 1e-3}, 0.0);
    int n = collide_wall(b.view(), wall_point, up, 0.01, out);
    ASSERT_EQ(n, 2);
    for (int k = 0; k < n; ++k) {
        EXPECT_NEAR(out[k].h, 1e-3, 1e-15);
        expect_near_vec(out[k].n, {0, -1}, 1e-15);
        EXPECT_EQ(out[k].type, ContactType::edge_edge);
        EXPECT_TRUE(out[k].id == feature_pair(vertex_feature(4), edge_feature(0)) ||
                    out[k].id == feature_pair(vertex_feature(5), edge_feature(0)));
        EXPECT_NEAR(out[k].x.y, -1.0 - 0.5e-3, 1e-15);
    }
    // Corner: turned by 30 deg, vertex 4 (at 240 + 30 deg) points down.
    b.place({0.3, -1.0 + 1.0 - 2e-3}, pi / 6);
    n = collide_wall(b.view(), wall_point, up, 0.01, out);
    ASSERT_EQ(n, 1);
    EXPECT_NEAR(out[0].h, 2e-3, 1e-15);
    EXPECT_EQ(out[0].id, feature_pair(vertex_feature(4), edge_feature(0)));
    EXPECT_EQ(out[0].type, ContactType::corner_edge);
    // A tilted wall and a rigid motion: h unchanged, normal turned.
    const double phi = 0.7, cs = std::cos(phi), sn = std::sin(phi);
    b.place(rotate({0.3, -2e-3}, cs, sn), pi / 6 + phi);
    n = collide_wall(b.view(), rotate(wall_point, cs, sn), rotate(up, cs, sn), 0.01, out);
    ASSERT_EQ(n, 1);
    EXPECT_NEAR(out[0].h, 2e-3, 1e-14);
    expect_near_vec(out[0].n, rotate({0, -1}, cs, sn), 1e-15);
    // Rocking on the wall: continuous force, like the polygon floor.
    double last = -1, jump = 0;
    const int steps = 10000;
    for (int k = 0; k <= steps; ++k) {
        const double th = -0.2 + 0.4 * k / steps;
        b.place({0, 0}, th);
        double low = 1e300;
        for (const Vec2& v : b.v) low = std::min(low, v.y);
        b.place({0, -1.0 - low - 1e-3}, th);
        n = collide_wall(b.view(), wall_point, up, 0.0, out);
        double f = 0;
        for (int m = 0; m < n; ++m) f += out[m].h;
        if (last >= 0) jump = std::max(jump, std::abs(f - last));
        last = f;
    }
    EXPECT_LT(jump, 2.0 * 0.4 / steps);
}

TEST(ShadowOverlap, WallKeepsTheFourDeepestVertices) {
    Body b = regular(8, 1.0);
    b.place({0, 0}, 0.01);
    ShadowPoint out[4];
    const int n = collide_wall(b.view(), {0, 0.5}, {0, 1}, 0.0, out); // 5 vertices below 0.5
    ASSERT_EQ(n, 4);
    std::set<std::uint32_t> got;
    for (int k = 0; k < n; ++k) got.insert(out[k].id);
    // Five vertices lie below the line (0, 4, 5, 6, 7); the shallowest (vertex 0) is dropped.
    std::vector<std::pair<double, int>> depths;
    for (int k = 0; k < 8; ++k) depths.push_back({0.5 - b.v[k].y, k});
    std::sort(depths.rbegin(), depths.rend());
    for (int k = 0; k < 4; ++k)
        EXPECT_TRUE(got.count(feature_pair(vertex_feature(depths[k].second), edge_feature(0))));
}
