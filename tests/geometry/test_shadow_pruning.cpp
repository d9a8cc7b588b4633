// The SAT's edge pruning (PolygonView::offset / inradius, src/geometry/ShadowOverlap): an edge is
// skipped only when the centre-distance bound
//   s_k <= N_k.(c_b - c_a) - offset_k - inradius_b
// proves that its separation is below one already reached, so the narrow phase must return
// exactly what the brute-force search returns: the same points (bit for bit), the same cached
// separating axis and reference edge, step after step. Checked on random walks of pairs of the
// study's hexagons, regular hexagons, squares and elongated rectangles through approach, contact,
// deep overlap and separation, in both normal variants, with and without alert distance.
#include "geometry/ShadowOverlap.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <numbers>
#include <random>
#include <vector>

using namespace granula;

namespace {

constexpr double pi = std::numbers::pi;

struct Body {
    std::vector<Vec2> local, local_normal, v, normal;
    std::vector<double> length, offset;
    std::vector<double> soa = std::vector<double>(soa_stride);
    Vec2 c;
    double inradius = 0.0;

    explicit Body(std::vector<Vec2> pts) : local(std::move(pts)) {
        const std::size_t n = local.size();
        for (std::size_t k = 0; k < n; ++k) {
            const Vec2 e = local[(k + 1) % n] - local[k];
            length.push_back(norm(e));
            local_normal.push_back({e.y / norm(e), -e.x / norm(e)});
        }
        v = local;
        normal = local_normal;
        offset.resize(n);
    }
    void place(Vec2 centre, double angle) {
        c = centre;
        const double cs = std::cos(angle), sn = std::sin(angle);
        inradius = 1e300;
        for (std::size_t k = 0; k < local.size(); ++k) {
            v[k] = c + rotate(local[k], cs, sn);
            normal[k] = rotate(local_normal[k], cs, sn);
            offset[k] = dot(normal[k], v[k] - c);
            inradius = std::min(inradius, offset[k]);
        }
        if (v.size() <= static_cast<std::size_t>(soa_width))
            write_soa(v.data(), normal.data(), length.data(), static_cast<int>(v.size()),
                      soa.data());
    }
    PolygonView brute() const {
        return PolygonView{v.data(), normal.data(), length.data(), static_cast<int>(v.size()), c};
    }
    PolygonView pruned() const {
        return PolygonView{v.data(), normal.data(), length.data(), static_cast<int>(v.size()),
                           c,        offset.data(), inradius};
    }
    PolygonView padded() const {
        // No arrays: the block must be all the narrow phase reads (as in pair polygon/shadow).
        return PolygonView{nullptr, nullptr, nullptr, static_cast<int>(v.size()),
                           c,       nullptr, 0.0,     soa.data()};
    }
};

Body polygon_of(int kind, double scale) {
    std::vector<Vec2> p;
    if (kind == 0 || kind == 1) { // the study's hexagon at alpha 0.3, or the regular one
        const double alpha = kind == 0 ? 0.3 : 1.0 - std::sqrt(3.0) / 2.0;
        const double beta = pi / 3.0 - std::acos(1.0 - alpha);
        for (int k = 0; k < 3; ++k) {
            const double a = 2.0 * pi * k / 3.0;
            p.push_back({scale * std::cos(a - beta), scale * std::sin(a - beta)});
            p.push_back({scale * std::cos(a + beta), scale * std::sin(a + beta)});
        }
    } else { // a square or an 8:1 rectangle
        const double w = scale, h = kind == 2 ? scale : scale / 8;
        p = {{-w / 2, -h / 2}, {w / 2, -h / 2}, {w / 2, h / 2}, {-w / 2, h / 2}};
    }
    return Body(p);
}

bool same_point(const ShadowPoint& a, const ShadowPoint& b) {
    return std::memcmp(&a.x, &b.x, sizeof(Vec2)) == 0 &&
           std::memcmp(&a.n, &b.n, sizeof(Vec2)) == 0 &&
           std::memcmp(&a.h, &b.h, sizeof(double)) == 0 && a.id == b.id && a.type == b.type &&
           a.fallback == b.fallback;
}

} // namespace

TEST(ShadowPruning, PrunedSearchReturnsTheBruteForceAnswerBitForBit) {
    std::mt19937_64 rng(20261215);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    long long compared = 0, in_contact = 0, skipped_work = 0;
    for (int walk = 0; walk < 400; ++walk) {
        Body a = polygon_of(static_cast<int>(u(rng) * 4), 1.0 + 2.0 * u(rng));
        Body b = polygon_of(static_cast<int>(u(rng) * 4), 1.0 + 2.0 * u(rng));
        const NormalMode mode = walk % 2 ? NormalMode::common : NormalMode::vertex_edge;
        const double alert = walk % 3 == 0 ? 0.01 : 0.0;
        // Far coordinates too: the bound's rounding margin must cover them.
        const Vec2 origin = walk % 5 == 0 ? Vec2{1e4, -3e3} : Vec2{0.3, 0.2};
        double ta = 2 * pi * u(rng), tb = 2 * pi * u(rng), wa = 0.02 * (u(rng) - 0.5),
               wb = 0.02 * (u(rng) - 0.5);
        const double reach = 4.0 * u(rng) + 2.0, dir = 2 * pi * u(rng);
        Vec2 rel{reach * std::cos(dir), reach * std::sin(dir)};
        const Vec2 vel = -(0.004 + 0.004 * u(rng)) * rel; // through contact and beyond
        ShadowState brute_state, pruned_state;
        for (int step = 0; step < 400; ++step) {
            a.place(origin, ta);
            b.place(origin + rel, tb);
            ShadowPoint p[4], q[4];
            const int n = collide(a.brute(), b.brute(), brute_state, alert, mode, p);
            const int m = collide(a.pruned(), b.pruned(), pruned_state, alert, mode, q);
            ASSERT_EQ(n, m) << "walk " << walk << " step " << step;
            for (int k = 0; k < n; ++k)
                ASSERT_TRUE(same_point(p[k], q[k])) << "walk " << walk << " step " << step;
            ASSERT_EQ(brute_state.sep_body, pruned_state.sep_body);
            ASSERT_EQ(brute_state.sep_edge, pruned_state.sep_edge);
            ASSERT_EQ(brute_state.ref_body, pruned_state.ref_body);
            ASSERT_EQ(brute_state.ref_edge, pruned_state.ref_edge);
            ++compared;
            in_contact += n > 0 ? 1 : 0;
            // How much the bound prunes here (for the record: it must prune something).
            if (n > 0) {
                const Vec2 d = b.c - a.c;
                for (std::size_t k = 0; k < a.v.size(); ++k)
                    skipped_work += dot(a.normal[k], d) - a.offset[k] - b.inradius < -0.1 ? 1 : 0;
            }
            ta += wa;
            tb += wb;
            rel += vel;
        }
    }
    EXPECT_GT(in_contact, compared / 10);
    EXPECT_GT(skipped_work, in_contact);
}

// The padded structure-of-arrays SAT (PolygonView::soa) evaluates every edge without branches:
// it too must return the brute-force answer bit for bit, on the same walks (hexagons fill the
// padding exactly; squares and rectangles exercise the padded vertices and edges).
TEST(ShadowPruning, PaddedSearchReturnsTheBruteForceAnswerBitForBit) {
    std::mt19937_64 rng(20261216);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    long long compared = 0, in_contact = 0, separated = 0;
    for (int walk = 0; walk < 400; ++walk) {
        Body a = polygon_of(static_cast<int>(u(rng) * 4), 1.0 + 2.0 * u(rng));
        Body b = polygon_of(static_cast<int>(u(rng) * 4), 1.0 + 2.0 * u(rng));
        const NormalMode mode = walk % 2 ? NormalMode::common : NormalMode::vertex_edge;
        const double alert = walk % 3 == 0 ? 0.01 : 0.0;
        const Vec2 origin = walk % 5 == 0 ? Vec2{1e4, -3e3} : Vec2{0.3, 0.2};
        double ta = 2 * pi * u(rng), tb = 2 * pi * u(rng), wa = 0.02 * (u(rng) - 0.5),
               wb = 0.02 * (u(rng) - 0.5);
        const double reach = 4.0 * u(rng) + 2.0, dir = 2 * pi * u(rng);
        Vec2 rel{reach * std::cos(dir), reach * std::sin(dir)};
        const Vec2 vel = -(0.004 + 0.004 * u(rng)) * rel;
        ShadowState brute_state, padded_state;
        for (int step = 0; step < 400; ++step) {
            a.place(origin, ta);
            b.place(origin + rel, tb);
            ShadowPoint p[4], q[4];
            const int n = collide(a.brute(), b.brute(), brute_state, alert, mode, p);
            const int m = collide(a.padded(), b.padded(), padded_state, alert, mode, q);
            ASSERT_EQ(n, m) << "walk " << walk << " step " << step;
            for (int k = 0; k < n; ++k)
                ASSERT_TRUE(same_point(p[k], q[k])) << "walk " << walk << " step " << step;
            ASSERT_EQ(brute_state.sep_body, padded_state.sep_body);
            ASSERT_EQ(brute_state.sep_edge, padded_state.sep_edge);
            ASSERT_EQ(brute_state.ref_body, padded_state.ref_body);
            ASSERT_EQ(brute_state.ref_edge, padded_state.ref_edge);
            ++compared;
            in_contact += n > 0 ? 1 : 0;
            separated += brute_state.sep_body >= 0 ? 1 : 0;
            ta += wa;
            tb += wb;
            rel += vel;
        }
    }
    EXPECT_GT(in_contact, compared / 10);
    EXPECT_GT(separated, compared / 10);
}

// A padded polygon against one too large for a block (an octagon) goes through the generic
// search, reading the padded one through its block only: still the brute-force answer.
TEST(ShadowPruning, PaddedAgainstUnpaddedReturnsTheBruteForceAnswerBitForBit) {
    std::mt19937_64 rng(20261217);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::vector<Vec2> octagon;
    for (int k = 0; k < 8; ++k)
        octagon.push_back({std::cos(2 * pi * k / 8 + 0.1), std::sin(2 * pi * k / 8 + 0.1)});
    long long compared = 0, in_contact = 0;
    for (int walk = 0; walk < 200; ++walk) {
        Body a = polygon_of(static_cast<int>(u(rng) * 4), 1.0 + 2.0 * u(rng));
        Body b(octagon);
        const bool a_first = walk % 2 == 0;
        const NormalMode mode = walk % 4 < 2 ? NormalMode::common : NormalMode::vertex_edge;
        const double alert = walk % 3 == 0 ? 0.01 : 0.0;
        double ta = 2 * pi * u(rng), tb = 2 * pi * u(rng), wa = 0.02 * (u(rng) - 0.5),
               wb = 0.02 * (u(rng) - 0.5);
        const double reach = 4.0 * u(rng) + 2.0, dir = 2 * pi * u(rng);
        Vec2 rel{reach * std::cos(dir), reach * std::sin(dir)};
        const Vec2 vel = -(0.004 + 0.004 * u(rng)) * rel;
        ShadowState brute_state, mixed_state;
        for (int step = 0; step < 400; ++step) {
            a.place({0.3, 0.2}, ta);
            b.place(Vec2{0.3, 0.2} + rel, tb);
            ShadowPoint p[4], q[4];
            const int n = a_first ? collide(a.brute(), b.brute(), brute_state, alert, mode, p)
                                  : collide(b.brute(), a.brute(), brute_state, alert, mode, p);
            const int m = a_first ? collide(a.padded(), b.pruned(), mixed_state, alert, mode, q)
                                  : collide(b.pruned(), a.padded(), mixed_state, alert, mode, q);
            ASSERT_EQ(n, m) << "walk " << walk << " step " << step;
            for (int k = 0; k < n; ++k)
                ASSERT_TRUE(same_point(p[k], q[k])) << "walk " << walk << " step " << step;
            ASSERT_EQ(brute_state.sep_body, mixed_state.sep_body);
            ASSERT_EQ(brute_state.sep_edge, mixed_state.sep_edge);
            ASSERT_EQ(brute_state.ref_body, mixed_state.ref_body);
            ASSERT_EQ(brute_state.ref_edge, mixed_state.ref_edge);
            ++compared;
            in_contact += n > 0 ? 1 : 0;
            ta += wa;
            tb += wb;
            rel += vel;
        }
    }
    EXPECT_GT(in_contact, compared / 10);
}
