// The SAT's edge pruning (PolygonView::offset / inradius, src/geometry/ShadowOverlap): an edge is
// skipped only when the centre-distance bound
//   s_k <= N_k.(c_b - c_a) - offset_k - inradius_b
// proves that its separation is below one already reached, so the narrow phase must return
// exactly what the brute-force search returns: the same points (bit for bit), the same cached
// separating axis and reference edge, step after step. Checked on random walks of pairs of the
// study's hexagons, regular hexagons, squares and elongated rectangles through approach, contact,
// deep overlap and separation, in both normal variants, with and without alert distance.
#include "geometry/CertifiedShadow.h"
#include "geometry/ShadowOverlap.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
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

/// A pair walked through approach, contact, deep overlap and separation: two polygons (b given,
/// or drawn like a) turning at constant rates, their offset moving straight through each other.
struct Walk {
    Body a, b;
    double ta = 0.0, tb = 0.0, wa = 0.0, wb = 0.0;
    Vec2 rel, vel;
    // Alternated with the walk's number: both normal variants, alert 0 and 0.01, and far
    // coordinates (rounding margins must cover them).
    NormalMode mode = NormalMode::vertex_edge;
    double alert = 0.0;
    Vec2 origin;
    void place() {
        a.place(origin, ta);
        b.place(origin + rel, tb);
    }
    void advance() {
        ta += wa;
        tb += wb;
        rel += vel;
    }
};

Walk random_walk(std::mt19937_64& rng, int walk, const std::vector<Vec2>* fixed_b = nullptr) {
    std::uniform_real_distribution<double> u(0.0, 1.0);
    Body a = polygon_of(static_cast<int>(u(rng) * 4), 1.0 + 2.0 * u(rng));
    Body b = fixed_b != nullptr ? Body(*fixed_b)
                                : polygon_of(static_cast<int>(u(rng) * 4), 1.0 + 2.0 * u(rng));
    Walk w{
        std::move(a), std::move(b), 0.0, 0.0, 0.0, 0.0, {}, {}, NormalMode::vertex_edge, 0.0, {}};
    w.mode = walk % 2 ? NormalMode::common : NormalMode::vertex_edge;
    w.alert = walk % 3 == 0 ? 0.01 : 0.0;
    w.origin = walk % 5 == 0 ? Vec2{1e4, -3e3} : Vec2{0.3, 0.2};
    w.ta = 2 * pi * u(rng);
    w.tb = 2 * pi * u(rng);
    w.wa = 0.02 * (u(rng) - 0.5);
    w.wb = 0.02 * (u(rng) - 0.5);
    const double reach = 4.0 * u(rng) + 2.0, dir = 2 * pi * u(rng);
    w.rel = {reach * std::cos(dir), reach * std::sin(dir)};
    w.vel = -(0.004 + 0.004 * u(rng)) * w.rel; // through contact and beyond
    return w;
}

/// The same answer: as many points, each the same bit for bit, and the same cached axis and
/// reference edge.
bool same_answer(int n, const ShadowPoint* p, const ShadowState& s, int m, const ShadowPoint* q,
                 const ShadowState& t) {
    bool same = n == m && s.sep_body == t.sep_body && s.sep_edge == t.sep_edge &&
                s.ref_body == t.ref_body && s.ref_edge == t.ref_edge;
    for (int k = 0; same && k < n; ++k) same = same_point(p[k], q[k]);
    return same;
}

} // namespace

TEST(ShadowPruning, PrunedSearchReturnsTheBruteForceAnswerBitForBit) {
    std::mt19937_64 rng(20261215);
    long long compared = 0, in_contact = 0, skipped_work = 0;
    for (int walk = 0; walk < 400; ++walk) {
        Walk w = random_walk(rng, walk);
        const Body &a = w.a, &b = w.b;
        ShadowState brute_state, pruned_state;
        for (int step = 0; step < 400; ++step) {
            w.place();
            ShadowPoint p[4], q[4];
            const int n = collide(a.brute(), b.brute(), brute_state, w.alert, w.mode, p);
            const int m = collide(a.pruned(), b.pruned(), pruned_state, w.alert, w.mode, q);
            ASSERT_TRUE(same_answer(n, p, brute_state, m, q, pruned_state))
                << "walk " << walk << " step " << step;
            ++compared;
            in_contact += n > 0 ? 1 : 0;
            // How much the bound prunes here (for the record: it must prune something).
            if (n > 0) {
                const Vec2 d = b.c - a.c;
                for (std::size_t k = 0; k < a.v.size(); ++k)
                    skipped_work += dot(a.normal[k], d) - a.offset[k] - b.inradius < -0.1 ? 1 : 0;
            }
            w.advance();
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
    long long compared = 0, in_contact = 0, separated = 0;
    for (int walk = 0; walk < 400; ++walk) {
        Walk w = random_walk(rng, walk);
        const Body &a = w.a, &b = w.b;
        ShadowState brute_state, padded_state;
        for (int step = 0; step < 400; ++step) {
            w.place();
            ShadowPoint p[4], q[4];
            const int n = collide(a.brute(), b.brute(), brute_state, w.alert, w.mode, p);
            const int m = collide(a.padded(), b.padded(), padded_state, w.alert, w.mode, q);
            ASSERT_TRUE(same_answer(n, p, brute_state, m, q, padded_state))
                << "walk " << walk << " step " << step;
            ++compared;
            in_contact += n > 0 ? 1 : 0;
            separated += brute_state.sep_body >= 0 ? 1 : 0;
            w.advance();
        }
    }
    EXPECT_GT(in_contact, compared / 10);
    EXPECT_GT(separated, compared / 10);
}

// A padded polygon against one too large for a block (an octagon) goes through the generic
// search, reading the padded one through its block only: still the brute-force answer.
TEST(ShadowPruning, PaddedAgainstUnpaddedReturnsTheBruteForceAnswerBitForBit) {
    std::mt19937_64 rng(20261217);
    std::vector<Vec2> octagon;
    for (int k = 0; k < 8; ++k)
        octagon.push_back({std::cos(2 * pi * k / 8 + 0.1), std::sin(2 * pi * k / 8 + 0.1)});
    long long compared = 0, in_contact = 0;
    for (int walk = 0; walk < 200; ++walk) {
        Walk w = random_walk(rng, walk, &octagon);
        const Body &a = w.a, &b = w.b;
        const bool a_first = walk % 2 == 0;
        // Both variants for either order of the two polygons, near the origin.
        const NormalMode mode = walk % 4 < 2 ? NormalMode::common : NormalMode::vertex_edge;
        const double alert = w.alert;
        w.origin = {0.3, 0.2};
        ShadowState brute_state, mixed_state;
        for (int step = 0; step < 400; ++step) {
            w.place();
            ShadowPoint p[4], q[4];
            const int n = a_first ? collide(a.brute(), b.brute(), brute_state, alert, mode, p)
                                  : collide(b.brute(), a.brute(), brute_state, alert, mode, p);
            const int m = a_first ? collide(a.padded(), b.pruned(), mixed_state, alert, mode, q)
                                  : collide(b.pruned(), a.padded(), mixed_state, alert, mode, q);
            ASSERT_TRUE(same_answer(n, p, brute_state, m, q, mixed_state))
                << "walk " << walk << " step " << step;
            ++compared;
            in_contact += n > 0 ? 1 : 0;
            w.advance();
        }
    }
    EXPECT_GT(in_contact, compared / 10);
}

// The certified search (ShadowCertificate, set_soa_clock): with motion clocks that follow the
// contract of set_soa_clock, a pair whose clocks advanced by less than half the gap between its
// largest and third largest separation evaluates two edges only, and must still return the full
// search's answer bit for bit. Walks at several speeds, so that certificates are both used and
// expire; and a clock that does not advance must be caught (the certified path really runs).
namespace {

struct ClockedWalk {
    long long compared = 0, in_contact = 0, certified = 0, mismatches = 0;
    // The pair kernel's shortcuts (CertifiedShadow.h) taken on the same states: how often each
    // answered, and how often its answer was not collide()'s.
    long long through = 0, separated = 0, shortcut_mismatches = 0;
};

/// The penetrating points of collide()'s answer against certified_contact's ends: the same, in
/// order, bit for bit (no fallback among them).
bool same_ends(int m, const ShadowPoint* q, const ContactEnd& lo, const ContactEnd& hi) {
    const ContactEnd* ends[2];
    int count = 0;
    if (lo.h > 0.0) ends[count++] = &lo;
    if (hi.h > 0.0) ends[count++] = &hi;
    int k = 0;
    for (int r = 0; r < m; ++r) {
        if (!(q[r].h > 0.0)) continue;
        if (k == count || q[r].fallback) return false;
        const ContactEnd& e = *ends[k++];
        const Vec2 x = unpack(e.x), n = unpack(e.n);
        if (std::memcmp(&x, &q[r].x, sizeof(Vec2)) != 0 ||
            std::memcmp(&n, &q[r].n, sizeof(Vec2)) != 0 ||
            std::memcmp(&e.h, &q[r].h, sizeof(double)) != 0 || e.id != q[r].id)
            return false;
    }
    return k == count;
}

ClockedWalk walk_with_clocks(std::uint64_t seed, int walks, bool honest_clock) {
    std::mt19937_64 rng(seed);
    ClockedWalk out;
    for (int walk = 0; walk < walks; ++walk) {
        Walk w = random_walk(rng, walk);
        Body &a = w.a, &b = w.b;
        const NormalMode mode = w.mode;
        const double alert = w.alert;
        const Vec2 origin = w.origin;
        double ra = 0.0, rb = 0.0;
        for (Vec2 p : a.local) ra = std::max(ra, norm(p));
        for (Vec2 p : b.local) rb = std::max(rb, norm(p));
        // Slow walks (quasi-static contacts: certificates last) start near touching; fast ones
        // (certificates expire) as drawn.
        const double speed = walk % 4 == 0 ? 1.0 : walk % 4 == 1 ? 0.1 : 0.01;
        if (speed < 1.0) {
            const double drawn = norm(w.rel); // uniform in [2, 6)
            const double scale = (0.9 + 0.3 * (drawn - 2.0) / 4.0) * (ra + rb) / drawn;
            w.rel = scale * w.rel;
            w.vel = scale * w.vel;
        }
        w.wa *= speed;
        w.wb *= speed;
        w.vel = speed * w.vel;
        double &ta = w.ta, &tb = w.tb;
        Vec2& rel = w.rel;
        ShadowState brute_state, clocked_state;
        ShadowCertificate certificate;
        double clock_a = 0.0, clock_b = 0.0, turn_a = 0.0, turn_b = 0.0;
        Vec2 last_a = origin, last_b = origin + rel;
        double last_ta = ta, last_tb = tb;
        const double arm = 4.0 * std::max(ra, rb) + alert;
        const int steps = speed < 1.0 ? 1500 : 400;
        for (int step = 0; step < steps; ++step) {
            w.place();
            if (honest_clock) { // set_soa_clock's contract
                clock_a += norm(a.c - last_a) + std::abs(ta - last_ta) * (ra + arm);
                clock_b += norm(b.c - last_b) + std::abs(tb - last_tb) * (rb + arm);
                turn_a += std::abs(ta - last_ta);
                turn_b += std::abs(tb - last_tb);
            }
            last_a = a.c;
            last_b = b.c;
            last_ta = ta;
            last_tb = tb;
            set_soa_clock(a.soa.data(), clock_a, turn_a);
            set_soa_clock(b.soa.data(), clock_b, turn_b);
            if (norm(rel) >= ra + rb + alert) // beyond reach: the caller drops the certificate
                certificate.drop();
            out.certified += clock_a + clock_b < certificate.expiry ? 1 : 0;
            ShadowPoint p[4], q[4];
            const int na = static_cast<int>(a.v.size()), nb = static_cast<int>(b.v.size());
            const bool separated =
                still_separated(a.soa.data(), na, b.soa.data(), nb, clocked_state, alert);
            ContactEnd lo{}, hi{};
            const bool through =
                certified_contact(a.soa.data(), na, b.soa.data(), nb, clocked_state, certificate,
                                  alert, mode, [&](const ContactEnds& ends) {
                                      lo = ends.end(0);
                                      hi = ends.end(1);
                                      return true;
                                  });
            const ShadowState before = clocked_state;
            const int n = collide(a.brute(), b.brute(), brute_state, alert, mode, p);
            const int m =
                collide(a.padded(), b.padded(), clocked_state, alert, mode, q, -1.0, &certificate);
            out.separated += separated ? 1 : 0;
            out.through += through ? 1 : 0;
            if ((separated && (through || m != 0)) ||
                (through &&
                 (!same_ends(m, q, lo, hi) || clocked_state.ref_body != before.ref_body ||
                  clocked_state.ref_edge != before.ref_edge))) {
                if (honest_clock)
                    ADD_FAILURE() << "walk " << walk << " step " << step
                                  << ": the pair kernel's shortcut is not collide()'s answer";
                ++out.shortcut_mismatches;
            }
            if (!same_answer(n, p, brute_state, m, q, clocked_state)) {
                if (honest_clock)
                    ADD_FAILURE() << "walk " << walk << " step " << step << ": " << n << " vs " << m
                                  << " points";
                ++out.mismatches;
                clocked_state = brute_state; // go on from the right state
                certificate.drop();
                if (honest_clock) return out;
            }
            ++out.compared;
            out.in_contact += n > 0 ? 1 : 0;
            w.advance();
        }
    }
    return out;
}

} // namespace

TEST(ShadowPruning, CertifiedSearchReturnsTheFullSearchAnswerBitForBit) {
    const ClockedWalk w = walk_with_clocks(20261218, 400, true);
    EXPECT_EQ(w.mismatches, 0);
    EXPECT_GT(w.in_contact, w.compared / 5);
    // The certificate must be what most contact steps of the slow walks run on.
    EXPECT_GT(w.certified, w.in_contact / 3);
    // The pair kernel's shortcuts (certified_contact, still_separated) answer as collide() does
    // whenever they answer, and they answer often: on a good part of the contact steps, and on
    // most separated ones along a cached axis.
    EXPECT_EQ(w.shortcut_mismatches, 0);
    EXPECT_GT(w.through, w.in_contact / 5);
    EXPECT_GT(w.separated, (w.compared - w.in_contact) / 3);
    RecordProperty("certified_through", static_cast<int>(w.through));
    RecordProperty("still_separated", static_cast<int>(w.separated));
}

TEST(ShadowPruning, AClockThatDoesNotAdvanceIsCaught) {
    // Clocks stuck at zero certify forever: the two old candidates go on being evaluated while
    // the polygons turn, and the answer must then differ from the full search somewhere.
    const ClockedWalk w = walk_with_clocks(20261218, 400, false);
    EXPECT_GT(w.mismatches, 0);
}

// The reference certificate (ShadowCertificate::reference) spares the search the separations,
// and the value of the reference edge's stands in as a placeholder within alert; the deep
// fallback (no penetrating end, SAT penetration) needs the true value. Forced here as in
// ShadowOverlap.FallbackGivesTheDeepestVertex: a small square beside a hexagon, with a reference
// edge of the hexagon that the square's shadow misses, kept by the hysteresis in the full search
// and by a certificate (made by hand: it claims that edge) in the certified one. Both must give
// the same fallback point.
TEST(ShadowPruning, AReferenceCertifiedPairStillGetsItsFallbackPoint) {
    Body i = polygon_of(1, 1.0), j = polygon_of(2, 0.2);
    int fallbacks = 0;
    for (int step = 0; step < 72; ++step)
        for (int edge = 0; edge < 6; ++edge) {
            const double dir = 2 * pi * step / 72.0;
            i.place({0.3, 0.2}, 0.0);
            j.place(Vec2{0.3, 0.2} + 0.8 * Vec2{std::cos(dir), std::sin(dir)}, 0.1 * step);
            set_soa_clock(i.soa.data(), 0.0, 0.0);
            set_soa_clock(j.soa.data(), 0.0, 0.0);
            ShadowState full, certified;
            full.ref_body = certified.ref_body = 0;
            full.ref_edge = certified.ref_edge = static_cast<std::int16_t>(edge);
            ShadowPoint p[4], q[4];
            const int n =
                collide(i.padded(), j.padded(), full, 0.0, NormalMode::vertex_edge, p, 1e9);
            if (n != 1 || !p[0].fallback) continue;
            ++fallbacks;
            ShadowCertificate c;
            c.candidate[0] = static_cast<std::int8_t>(edge);
            c.candidate[1] = static_cast<std::int8_t>((edge + 3) % 6);
            c.expiry = c.reference_expiry = std::numeric_limits<double>::infinity();
            c.reference = static_cast<std::int8_t>(edge);
            const int m = collide(i.padded(), j.padded(), certified, 0.0, NormalMode::vertex_edge,
                                  q, 1e9, &c);
            EXPECT_TRUE(same_answer(n, p, full, m, q, certified))
                << "direction " << step << ", edge " << edge << ": " << n << " vs " << m;
        }
    EXPECT_GT(fallbacks, 10); // the case is really reached
}
