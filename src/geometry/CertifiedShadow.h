#pragma once
// The narrow phase of a pair of padded polygons (write_soa) that holds a valid certificate
// (ShadowCertificate), in its common case, inline for a pair loop.
//
// Why a second entry point: in a dense packing nearly every contacting pair is certified, keeps
// its reference and incident edges from one step to the next, and its narrow phase is then ~150
// arithmetic instructions; through collide() it costs twice that, in the call, the views and the
// search's bookkeeping for cases that do not arise. collide_certified() does only the common
// case, with the same operations on the same values as collide(), so its points are collide()'s
// bit for bit; anything else it declines (returns -1, having written nothing), and the caller
// runs collide(), which decides it.
#include "geometry/ShadowOverlap.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace granula {

namespace shadow_block {

/// The edge after edge k of an n-gon (vertex k + 1). A mask, not a branch: which edge of a pair
/// is the last is as good as random from one pair to the next.
inline int next_edge(int k, int n) {
    const int k1 = k + 1;
    return k1 & -static_cast<int>(k1 != n);
}

inline Vec2 vertex(const double* block, int k) {
    return {block[k], block[soa_width + k]};
}
inline Vec2 normal(const double* block, int k) {
    return {block[2 * soa_width + k], block[3 * soa_width + k]};
}
inline double length(const double* block, int k) {
    return block[5 * soa_width + k];
}

/// Separation of b's vertices from edge k of a (both padded): n.x v.x + n.y v.y minimised over
/// b's vertices, minus normal[k].vertex[k], vectorised across b's vertices. The products and sums
/// are those of a scalar loop, and so is the minimum (the least value whatever the order; only
/// the sign of a zero minimum could differ, which no comparison sees).
inline double separation_across(const double* a, int k, const double* b) {
#if defined(__SSE2__)
    static_assert(soa_width == 6);
    const __m128d nx = _mm_set1_pd(a[2 * soa_width + k]), ny = _mm_set1_pd(a[3 * soa_width + k]);
    const auto along = [&](int w) {
        return _mm_add_pd(_mm_mul_pd(nx, _mm_loadu_pd(b + w)),
                          _mm_mul_pd(ny, _mm_loadu_pd(b + soa_width + w)));
    };
    __m128d m = _mm_min_pd(_mm_min_pd(along(0), along(2)), along(4));
    m = _mm_min_sd(m, _mm_unpackhi_pd(m, m));
    return _mm_cvtsd_f64(m) - a[4 * soa_width + k];
#else
    const double nx = a[2 * soa_width + k], ny = a[3 * soa_width + k];
    double m = nx * b[0] + ny * b[soa_width];
    for (int w = 1; w < soa_width; ++w) m = std::min(m, nx * b[w] + ny * b[soa_width + w]);
    return m - a[4 * soa_width + k];
#endif
}

#if defined(__SSE2__)
/// (x, y) of vertex k (or, at offset 2 soa_width, of edge normal k) of a block, in one register.
inline __m128d load_pair(const double* block, int k) {
    return _mm_loadh_pd(_mm_load_sd(block + k), block + soa_width + k);
}
/// dot(a, b) of two packed pairs: a.x b.x + a.y b.y, Vec2's dot, rounding for rounding.
inline double dot_pair(__m128d a, __m128d b) {
    const __m128d m = _mm_mul_pd(a, b);
    return _mm_cvtsd_f64(_mm_add_sd(m, _mm_unpackhi_pd(m, m)));
}
/// c ? x : y, lane by lane, by a mask (exact).
inline __m128d blend(__m128d mask, __m128d x, __m128d y) {
    return _mm_or_pd(_mm_and_pd(mask, x), _mm_andnot_pd(mask, y));
}
#endif

} // namespace shadow_block

/// collide() of polygons i and j (padded blocks a of n_i vertices, b of n_j, with motion clocks)
/// when it is the common case of a certified pair:
///   - a pair separated along its cached axis by more than alert: returns 0;
///   - else, while the certificate holds: both candidates within alert, the larger still last
///     step's reference edge (the hysteresis has nothing to decide), the incident edge certified
///     too, a common segment that is not empty and a penetrating end if the pair penetrates
///     (no deep fallback): returns the points, in out[0, count) (later slots may be written).
///     While the reference certificate holds too (ShadowCertificate::reference_expiry), the
///     candidates are not even evaluated; when it has run out they are, and it is renewed (the
///     only write, to the certificate; a valid certificate is all the search needs).
/// Returns -1 otherwise, having written no state: call collide(). It always
/// does for Mode A (NormalMode::common, the option) and without SSE2.
/// Branches: which polygon holds the reference edge, which block a candidate is on, and whether
/// each end of the segment is an incident vertex or a clipped reference vertex change at random
/// from one pair to the next; as branches they were ~3 mispredictions per pair (callgrind's
/// branch simulation), so they are selections: both kinds of end are computed and blended.
[[gnu::always_inline]] inline int collide_certified(const double* a, int n_i, const double* b,
                                                    int n_j, const ShadowState& state,
                                                    ShadowCertificate& certificate, double alert,
                                                    NormalMode mode, ShadowPoint out[4]) {
#if defined(__SSE2__)
    using namespace shadow_block;
    constexpr double infinity = std::numeric_limits<double>::infinity();
    const double* const block[2] = {a, b};
    const int vertices[2] = {n_i, n_j};
    if (state.sep_body >= 0) { // last step's separating axis
        const int side = state.sep_body;
        if (state.sep_edge < vertices[side] &&
            separation_across(block[side], state.sep_edge, block[side ^ 1]) > alert)
            return 0;
        return -1;
    }
    const double clock = a[soa_clock] + b[soa_clock];
    if (state.ref_body < 0 || mode != NormalMode::vertex_edge || !(clock < certificate.expiry))
        return -1;
    int ref = certificate.reference;
    double s_best = std::numeric_limits<double>::quiet_NaN(); // unknown (at most alert)
    if (!(clock < certificate.reference_expiry)) {
        const int c0 = certificate.candidate[0], c1 = certificate.candidate[1];
        const auto candidate = [&](int c) __attribute__((always_inline)) {
            const int side = c >= soa_width ? 1 : 0;
            return separation_across(block[side], c - soa_width * side, block[side ^ 1]);
        };
        const double v0 = candidate(c0), v1 = candidate(c1);
        if (v0 > alert || v1 > alert) return -1;
        const bool second = v1 > v0 || (v1 == v0 && c1 < c0);
        ref = second ? c1 : c0;
        s_best = second ? v1 : v0;
        if (!(s_best > -infinity)) return -1;
        certificate.certify_reference(ref, s_best, second ? v0 : v1, clock, alert,
                                      std::abs(a[0]) + std::abs(a[soa_width]) + std::abs(b[0]) +
                                          std::abs(b[soa_width]));
    }
    if (ref != state.ref_body * soa_width + state.ref_edge) return -1;
    if (certificate.incident_of != ref ||
        !(a[soa_clock + 1] + b[soa_clock + 1] < certificate.incident_expiry))
        return -1;

    const int rb = ref >= soa_width ? 1 : 0; // 1: the reference edge is j's
    const double* R = block[rb];             // owner of the reference edge
    const double* I = block[rb ^ 1];         // owner of the incident edge
    const int rk = ref - soa_width * rb, e = certificate.incident;
    const int rk1 = next_edge(rk, vertices[rb]), e1 = next_edge(e, vertices[rb ^ 1]);
    const __m128d n = load_pair(R, 2 * soa_width + rk), v_ref = load_pair(R, rk);
    const __m128d ne = load_pair(I, 2 * soa_width + e);
    const __m128d p = load_pair(I, e), q = load_pair(I, e1);
    const double L = length(R, rk);
    // t = perp(n) = (-n.y, n.x): s = t.(x - v_ref) = -n.y dx + n.x dy, Vec2's order.
    const __m128d t = _mm_xor_pd(_mm_shuffle_pd(n, n, 1), _mm_set_pd(0.0, -0.0));
    const double sp = dot_pair(t, _mm_sub_pd(p, v_ref)), sq = dot_pair(t, _mm_sub_pd(q, v_ref));
    const bool q_low = sq <= sp;
    // Only compared from here on, so min and max (equal values either way) serve.
    const double s_lo = std::min(sp, sq), s_hi = std::max(sp, sq);
    const double eps_s = 1e-9 * L;
    if (std::max(0.0, s_lo) > std::min(L, s_hi) + eps_s) return -1; // empty segment

    // Normals from i to j: the reference edge's, and the incident edge's (which points from I).
    // (Sign bits and masks from rb, not selections: GCC turns those into branches.)
    const __m128d flip = _mm_castsi128_pd(_mm_set1_epi64x(static_cast<long long>(rb) << 63));
    const __m128d n_ij = _mm_xor_pd(n, flip);
    const __m128d ne_ij = _mm_xor_pd(ne, _mm_xor_pd(flip, _mm_set1_pd(-0.0)));
    int count = 0, positive = 0;
    const auto end = [&]<bool Low>() __attribute__((always_inline)) {
        // The end is a vertex against an edge, at depth h = N.(P - V), at V + (h/2) N: an
        // incident vertex against the reference edge (inside it), or else a reference vertex
        // against the incident edge (Mode B'). One computation on selected operands.
        const bool inside = Low ? s_lo >= -eps_s : s_hi <= L + eps_s;
        const int take = -static_cast<int>(inside);
        const __m128d mask = _mm_castsi128_pd(_mm_set1_epi64x(take));
        const int vi = e ^ ((e ^ e1) & -static_cast<int>(Low == q_low)); // incident vertex
        const int vr = Low ? rk : rk1;                                   // reference vertex
        const __m128d v = load_pair(block[rb ^ static_cast<int>(inside)], vr ^ ((vi ^ vr) & take));
        const __m128d normal = blend(mask, n, ne);
        const double h = dot_pair(normal, _mm_sub_pd(blend(mask, v_ref, p), v));
        // Its feature pair: (edge rk, vertex vi) or (vertex vr, edge e), reference's first, then
        // as (on i, on j): halves swapped when the reference is j's.
        const int on_ref = vr ^ ((rk ^ vr) & take), on_inc = e ^ ((vi ^ e) & take);
        const std::uint32_t by_ref = feature_pair(
            (static_cast<std::uint32_t>(on_ref) << 1) | static_cast<std::uint32_t>(inside),
            (static_cast<std::uint32_t>(on_inc) << 1) | static_cast<std::uint32_t>(!inside));
        ShadowPoint& o = out[count];
        _mm_storeu_pd(&o.x.x, _mm_add_pd(v, _mm_mul_pd(_mm_set1_pd(0.5 * h), normal)));
        _mm_storeu_pd(&o.n.x, blend(mask, n_ij, ne_ij));
        o.h = h;
        o.id = std::rotl(by_ref, 16 * rb);
        o.fallback = false;
        count += h > -alert ? 1 : 0;
        positive += h > 0.0 ? 1 : 0;
    };
    end.template operator()<true>();
    end.template operator()<false>();
    // The deep fallback (s_best < 0), or with s_best unknown, whether it is one.
    if (positive == 0 && !(s_best >= 0.0)) return -1;
    const ContactType type = positive >= 2 ? ContactType::edge_edge : ContactType::corner_edge;
    out[0].type = out[1].type = out[2].type = type;
    return count;
#else
    (void)a, (void)n_i, (void)b, (void)n_j, (void)state, (void)certificate, (void)alert;
    (void)mode, (void)out;
    return -1;
#endif
}

} // namespace granula
