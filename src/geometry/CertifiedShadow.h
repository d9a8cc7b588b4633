#pragma once
// The narrow phase of a pair certified through: what collide() answers for two padded polygons
// whose reference edge is certified (ShadowCertificate::reference: last step's reference edge
// is still the one, and the pair is within alert), computed from the two blocks with no search
// of the reference edge, for a pair kernel that keeps its points in registers (pair_style
// polygon/shadow's hot path). The incident edge is certified too (ShadowCertificate::incident)
// or searched over six normals and certified anew, as collide() does.
//
// Why it exists: in a dense packing nearly every contacting pair is certified through (10,353 of
// 10,357 on the benchmark's hexagons), and for such a pair collide() evaluates no separation;
// what is left is the common segment's two ends. collide() hands them over in an array of
// ShadowPoint (types, fallback flags, ends within alert) which the pair loop reads back, and the
// loop was bound by that traffic (doc/validation/benchmark.md, eighth and ninth passes). The
// ends here are the same expressions as collide()'s on the same doubles, so the points are the
// same bit for bit (tests/geometry/test_shadow_pruning.cpp compares them on random walks).
//
// Only the penetrating ends (h > 0) count. No answer when the pair is not certified through,
// when the common segment is empty or when no end penetrates: the caller then runs collide(),
// which finds the state untouched and the certificate as it would have left it itself (only the
// incident edge's part is written here, with collide()'s values), and handles the deep fallback
// and the ends within alert.
#include "core/Lanes.h"
#include "core/PackedVec2.h"
#include "core/Select.h"
#include "geometry/PaddedSearch.h"
#include "geometry/ShadowOverlap.h"

#include <algorithm>
#include <cstdint>
#include <limits>

namespace granula {

/// An end of the common segment: a ShadowPoint (no fallback), its vectors packed.
struct ContactEnd {
    PackedVec2 x;     ///< middle of the overlap
    PackedVec2 n;     ///< unit normal from i to j
    double h;         ///< overlap: the end penetrates when h > 0
    std::uint32_t id; ///< canonical feature pair
};

/// Both ends of the common segment, lane 0 the low end and lane 1 the high one (collide()'s
/// order): the register path computes them, and their law, together, with no branch on which of
/// them penetrates (which is random from one pair to the next).
struct ContactEnds {
    Lanes x, y;          ///< middle of the overlap
    Lanes nx, ny;        ///< unit normal from i to j
    Lanes h;             ///< overlap: an end penetrates when its h > 0
    std::uint32_t id[2]; ///< canonical feature pairs
    ContactEnd end(int k) const { return {pack(x[k], y[k]), pack(nx[k], ny[k]), h[k], id[k]}; }
};

/// collide()'s first test for padded blocks bi, bj of ni, nj vertices: still separated by more
/// than alert along last step's separating axis (collide() then returns no point and writes
/// nothing).
[[gnu::always_inline]] inline bool still_separated(const double* bi, int ni, const double* bj,
                                                   int nj, const ShadowState& state, double alert) {
    if (state.sep_body < 0) return false;
    const bool on_i = state.sep_body == 0;
    return state.sep_edge < (on_i ? ni : nj) &&
           padded_separation(on_i ? bi : bj, state.sep_edge, on_i ? bj : bi) > alert;
}

/// collide(i, j, state, alert, mode, ...)'s points for padded blocks bi, bj of ni, nj <=
/// soa_width vertices with motion clocks, when state and certificate show the pair certified
/// through (see the file's comment): calls use(ends) with the two ends of the common segment
/// (ContactEnds: low then high, collide()'s order; an end penetrates when its h > 0, and one at
/// least does), and returns what it returns. False, without calling it, when there is no answer
/// here (run collide()). A continuation rather than a returned struct: the ends stay in registers.
template <class Use>
[[gnu::always_inline]] inline bool
certified_contact(const double* bi, int ni, const double* bj, int nj, const ShadowState& state,
                  ShadowCertificate& certificate, double alert, NormalMode mode, Use&& use) {
    // collide()'s conditions, in its order: not separated along a cached axis, both candidates'
    // certificate valid, and last step's reference edge the certified larger one.
    if (state.sep_body >= 0 || state.ref_body < 0) return false;
    const int ref_id = state.ref_body * soa_width + state.ref_edge;
    const double clock = bi[soa_clock] + bj[soa_clock];
    if (!(clock < certificate.expiry)) return false;
    if (!(clock < certificate.reference_expiry) || certificate.reference != ref_id) {
        // The reference edge's own certificate lapsed (it lasts while the clocks advance by
        // less than the overlap, for a pair within alert 0): the two candidates decide, as in
        // collide(). Last step's reference edge still the larger, neither beyond alert: the same
        // answer, and the certificate renewed with collide()'s values; else collide() decides.
        const CandidateSeparations cs = candidate_separations(bi, bj, certificate);
        if (cs.v0 > alert || cs.v1 > alert || cs.larger() != ref_id ||
            !(cs.larger_value() > -std::numeric_limits<double>::infinity()))
            return false;
        certificate.certify_reference(cs.larger(), cs.larger_value(), cs.other_value(), clock,
                                      alert, coordinate_scale(bi, bj));
    }

    const bool ref_is_i = state.ref_body == 0;
    // Which polygon holds the reference edge is random from pair to pair: chosen by moves, not
    // branches (core/Select.h), as are the indices that wrap around.
    const double* R = pick(ref_is_i, bi, bj); // owner of the reference edge
    const double* I = pick(ref_is_i, bj, bi); // owner of the incident edge
    const int nR = pick(ref_is_i, ni, nj), nI = pick(ref_is_i, nj, ni);
    const int rk = state.ref_edge;
    const int rk1 = pick(rk + 1 == nR, 0, rk + 1);
    const auto vertex = [](const double* b, int k) { return pack(b[k], b[soa_width + k]); };
    const PackedVec2 n = pack(R[2 * soa_width + rk], R[3 * soa_width + rk]);
    const PackedVec2 a = vertex(R, rk);
    const double L = R[4 * soa_width + rk];
    const PackedVec2 t = perp(n);

    // The incident edge: certified, or searched (and certified anew) as collide() would.
    const double turn = bi[soa_clock + 1] + bj[soa_clock + 1];
    const int e = padded_incident_edge(I, nI, x_of(n), y_of(n), ref_id, turn, &certificate);
    if (e < 0) return false; // NaN normals: collide() decides
    const int e1 = pick(e + 1 == nI, 0, e + 1);
    const PackedVec2 p = vertex(I, e), q = vertex(I, e1);
    const PackedVec2 ne = pack(I[2 * soa_width + e], I[3 * soa_width + e]);
    const double sp = dot(t, p - a), sq = dot(t, q - a);

    const bool q_low = sq <= sp;
    const int v_lo = q_low ? e1 : e, v_hi = q_low ? e : e1;
    const double s_lo = q_low ? sq : sp, s_hi = q_low ? sp : sq;
    const double eps_s = 1e-9 * L;
    if (std::max(0.0, s_lo) > std::min(L, s_hi) + eps_s) return false; // empty: collide() decides

    // Each end, as collide()'s emit: an incident vertex on the reference edge (inside), or a
    // reference vertex against the incident edge (its normal's, or the common normal's,
    // measure). The low end is inside when s_lo >= -eps_s, the high one when s_hi <= L + eps_s.
    ContactEnds o;
    const bool in_lo = s_lo >= -eps_s, in_hi = s_hi <= L + eps_s;
    const std::uint32_t f_ref[2] = {pick(in_lo, edge_feature(rk), vertex_feature(rk)),
                                    pick(in_hi, edge_feature(rk), vertex_feature(rk1))};
    const std::uint32_t f_inc[2] = {pick(in_lo, vertex_feature(v_lo), edge_feature(e)),
                                    pick(in_hi, vertex_feature(v_hi), edge_feature(e))};
    for (int k = 0; k < 2; ++k) { // feature_pair(i's feature, j's): the features are < 2^16
        const std::uint32_t on_i = pick(ref_is_i, f_ref[k], f_inc[k]);
        o.id[k] = feature_pair(on_i, f_ref[k] ^ f_inc[k] ^ on_i);
    }
    const std::int64_t ref_bits = -static_cast<std::int64_t>(ref_is_i);
    const LaneMask ref_on_i{ref_bits, ref_bits};
    if (mode == NormalMode::vertex_edge) {
        // Both ends in the two lanes: one computation on selected operands (the vertex, the
        // normal of the edge it is measured against, a point of that edge), the same
        // operations on the same doubles as either case alone.
        const LaneMask inside = lanes(-s_lo, s_hi) <= lanes(eps_s, L + eps_s);
        const double* const v0 = pick(in_lo, I + v_lo, R + rk);
        const double* const v1 = pick(in_hi, I + v_hi, R + rk1);
        const Lanes vx = lanes(v0[0], v1[0]), vy = lanes(v0[soa_width], v1[soa_width]);
        const Lanes nx = select(inside, broadcast(x_of(n)), broadcast(x_of(ne)));
        const Lanes ny = select(inside, broadcast(y_of(n)), broadcast(y_of(ne)));
        const Lanes ox = select(inside, broadcast(x_of(a)), broadcast(x_of(p)));
        const Lanes oy = select(inside, broadcast(y_of(a)), broadcast(y_of(p)));
        o.h = nx * (ox - vx) + ny * (oy - vy);
        // v + (0.5 h) n as collide()'s emit, bit for bit: halving is exact, so (0.5 h) n and
        // h (0.5 n) are the same rounding of the same product, and the second waits on h for
        // one multiplication instead of two.
        o.x = vx + o.h * (0.5 * nx);
        o.y = vy + o.h * (0.5 * ny);
        // The reference edge's normal (inside) points from i to j when i holds the reference
        // edge; the incident edge's the other way round.
        const LaneMask flip = inside ^ ref_on_i;
        o.nx = negate_where(flip, nx);
        o.ny = negate_where(flip, ny);
    } else {
        // The common normal: both ends along the reference edge's; an end outside is the point
        // of the incident edge at the reference edge's end.
        const auto end = [&](bool low, bool inside) __attribute__((always_inline)) {
            if (inside) {
                const PackedVec2 v = vertex(I, low ? v_lo : v_hi);
                const double h = dot(n, a - v);
                return ContactEnd{v + (0.5 * h) * n, n, h, 0};
            }
            const double s_end = low ? 0.0 : L;
            const double ds = sq - sp;
            const double w = std::abs(ds) > 1e-300 ? (s_end - sp) / ds : 0.5;
            const PackedVec2 X = p + w * (q - p);
            const double h = dot(n, a - X);
            return ContactEnd{X + (0.5 * h) * n, n, h, 0};
        };
        const ContactEnd lo = end(true, in_lo), hi = end(false, in_hi);
        o.x = lanes(x_of(lo.x), x_of(hi.x));
        o.y = lanes(y_of(lo.x), y_of(hi.x));
        o.h = lanes(lo.h, hi.h);
        o.nx = negate_where(~ref_on_i, broadcast(x_of(n)));
        o.ny = negate_where(~ref_on_i, broadcast(y_of(n)));
    }
    const LaneMask penetrates = o.h > 0.0;
    if (!(penetrates[0] | penetrates[1])) return false;
    return use(o);
}

} // namespace granula
