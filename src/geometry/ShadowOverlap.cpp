#include "geometry/ShadowOverlap.h"

#include "geometry/PaddedSearch.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace granula {

namespace {

constexpr double infinity = std::numeric_limits<double>::infinity();

struct Axis {
    double s = -infinity; ///< separation: min over the other polygon's vertices of N.(w - v_k)
    int edge = 0;
};

// The polygon's data, from the padded block when there is one: a pair that reads only the two
// blocks touches ~10 cache lines instead of ~20 spread over five arrays (the scene's pair loop
// is bound by those misses). The values are the same doubles either way.
// Padded: the caller knows that p has its block (collide_pair<true>).
template <bool Padded = false> inline Vec2 vertex_at(const PolygonView& p, int k) {
    return Padded || p.soa != nullptr ? Vec2{p.soa[k], p.soa[soa_width + k]} : p.vertex[k];
}
template <bool Padded = false> inline Vec2 normal_at(const PolygonView& p, int k) {
    return Padded || p.soa != nullptr ? Vec2{p.soa[2 * soa_width + k], p.soa[3 * soa_width + k]}
                                      : p.normal[k];
}
template <bool Padded = false> inline double length_at(const PolygonView& p, int k) {
    return Padded || p.soa != nullptr ? p.soa[4 * soa_width + k] : p.length[k];
}

/// Separation of b's vertices from edge k of a.
inline double separation(const PolygonView& a, int k, const PolygonView& b) {
    if (a.soa != nullptr && b.soa != nullptr) return padded_separation(a.soa, k, b.soa);
    const Vec2 nk = normal_at(a, k);
    double m = dot(nk, vertex_at(b, 0));
    for (int w = 1; w < b.n; ++w) m = std::min(m, dot(nk, vertex_at(b, w)));
    return m - dot(nk, vertex_at(a, k));
}

/// SAT over a's edges: the edge with the largest separation of b (the first of equals). Stops at
/// the first edge that separates by more than alert. Edge `watch` has the known separation
/// s_watch. An edge whose separation cannot reach max(best so far, floor) is skipped when the
/// views carry offsets (PolygonView): by the bound there, its separation is below a value some
/// edge reaches (floor: one the caller knows is reached, <= alert), so it is neither the
/// largest nor the first to exceed alert (best <= alert while the loop runs): the answer, and the
/// axis cached for a separated pair, are those of the brute-force loop, bit for bit.
inline Axis best_axis(const PolygonView& a, const PolygonView& b, double alert, int watch,
                      double s_watch, double floor) {
    Axis best;
    const bool prune = a.offset != nullptr && b.offset != nullptr;
    const Vec2 d = b.centre - a.centre;
    // Rounding of the dot products: a few ulp of the coordinates; the margin covers it with room.
    const double margin =
        1e-9 * (a.inradius + b.inradius) + 1e-13 * (std::abs(a.centre.x) + std::abs(a.centre.y) +
                                                    std::abs(b.centre.x) + std::abs(b.centre.y));
    for (int k = 0; k < a.n; ++k) {
        double s;
        if (k == watch) {
            s = s_watch;
        } else {
            if (prune && dot(normal_at(a, k), d) - a.offset[k] - b.inradius + margin <
                             std::max(best.s, floor))
                continue;
            s = separation(a, k, b);
        }
        if (s > best.s) {
            best = {s, k};
            if (s > alert) return best;
        }
    }
    return best;
}

/// Separations of b's vertices from every edge of a, both padded (PolygonView::soa). Loops of
/// fixed length with the edges innermost, so that they vectorise across edges; the arithmetic
/// per value is that of separation() (n.x v.x + n.y v.y, the same minimum, then minus
/// normal[k].vertex[k]), so the values are the same bit for bit.
inline void separations_soa(const double* a, const double* b, double s[soa_width]) {
    const double* nx = a + 2 * soa_width;
    const double* ny = a + 3 * soa_width;
    const double* ax = a;
    const double* ay = a + soa_width;
    const double* bx = b;
    const double* by = b + soa_width;
#if defined(__SSE2__)
    // GCC does not vectorise std::min on doubles without -ffinite-math-only (it cannot prove
    // minpd's NaN and signed-zero rule equal to the selection), so the loop is written with SSE2:
    // _mm_min_pd(d, m) is d < m ? d : m, exactly std::min(m, d), and mul then add is what the
    // scalar code does, so the values stay those of separation().
    static_assert(soa_width % 2 == 0);
    __m128d m[soa_width / 2], vnx[soa_width / 2], vny[soa_width / 2];
    for (int h = 0; h < soa_width / 2; ++h) {
        vnx[h] = _mm_loadu_pd(nx + 2 * h);
        vny[h] = _mm_loadu_pd(ny + 2 * h);
        m[h] = _mm_add_pd(_mm_mul_pd(vnx[h], _mm_set1_pd(bx[0])),
                          _mm_mul_pd(vny[h], _mm_set1_pd(by[0])));
    }
    for (int w = 1; w < soa_width; ++w) {
        const __m128d x = _mm_set1_pd(bx[w]), y = _mm_set1_pd(by[w]);
        for (int h = 0; h < soa_width / 2; ++h)
            m[h] = _mm_min_pd(_mm_add_pd(_mm_mul_pd(vnx[h], x), _mm_mul_pd(vny[h], y)), m[h]);
    }
    for (int h = 0; h < soa_width / 2; ++h)
        _mm_storeu_pd(s + 2 * h,
                      _mm_sub_pd(m[h], _mm_add_pd(_mm_mul_pd(vnx[h], _mm_loadu_pd(ax + 2 * h)),
                                                  _mm_mul_pd(vny[h], _mm_loadu_pd(ay + 2 * h)))));
#else
    double m[soa_width];
    for (int k = 0; k < soa_width; ++k) m[k] = nx[k] * bx[0] + ny[k] * by[0];
    for (int w = 1; w < soa_width; ++w)
        for (int k = 0; k < soa_width; ++k) m[k] = std::min(m[k], nx[k] * bx[w] + ny[k] * by[w]);
    for (int k = 0; k < soa_width; ++k) s[k] = m[k] - (nx[k] * ax[k] + ny[k] * ay[k]);
#endif
}

/// What best_axis returns, from all the separations: the first edge that separates by more than
/// alert if any (the brute-force loop stops there), else the largest (the first of equals).
inline Axis pick_axis(const double s[soa_width], double alert) {
    const int k = first_largest(s);
    if (k < 0) { // no value above -infinity (or NaNs): what the loop over the edges gives
        Axis best;
        for (int m = 0; m < soa_width; ++m)
            if (s[m] > best.s) best = {s[m], m};
        return best;
    }
    if (s[k] > alert) // separated (rare once the pair passed step 0): the first such edge
        for (int m = 0; m < soa_width; ++m)
            if (s[m] > alert) return {s[m], m};
    return {s[k], k};
}

/// Certifies the search just done (ShadowCertificate): the largest separation s1 (edge `top`
/// of the 12, i's edges then j's), the next largest edge as the second candidate, and the third
/// largest s3. Each separation changes by at most the motion of the two grains, which their
/// clocks add up, so while the clocks have advanced by less than (s1 - s3) / 2 no third edge
/// can reach either candidate, and evaluating the two decides exactly.
inline void certify(const double s[2 * soa_width], int top, double clock, double alert,
                    const double* a, const double* b, ShadowCertificate& certificate) {
    int second = -1;
    double s2 = -infinity;
    for (int k = 0; k < 2 * soa_width; ++k)
        if (k != top && s[k] > s2) {
            s2 = s[k];
            second = k;
        }
    double s3 = -infinity;
    for (int k = 0; k < 2 * soa_width; ++k)
        if (k != top && k != second) s3 = std::max(s3, s[k]);
    if (second < 0 || !(s[top] > s3)) return;
    // Rounding of the separations (a few ulp of the coordinates) and of the clocks.
    const double margin = 1e-13 * (coordinate_scale(a, b) + std::abs(clock)) + 1e-9 * (s[top] - s3);
    certificate.candidate[0] = static_cast<std::int8_t>(top);
    certificate.candidate[1] = static_cast<std::int8_t>(second);
    certificate.expiry = clock + 0.5 * (s[top] - s3) - margin;
    certificate.certify_reference(top, s[top], s2, clock, alert, coordinate_scale(a, b));
}

inline int next(int k, int n) {
    return k + 1 == n ? 0 : k + 1;
}

} // namespace

namespace {

/// collide() for two padded polygons (Padded: both views carry their blocks, which is then all
/// that is read) or any others: one body, compiled twice, so that the padded pairs of the hot
/// loop test nothing about their layout.
template <bool Padded>
[[gnu::always_inline]] inline int collide_pair(const PolygonView& pi, const PolygonView& pj,
                                               ShadowState& state, double alert, NormalMode mode,
                                               ShadowPoint out[4], double hysteresis,
                                               ShadowCertificate* certificate) {
    // 0. Temporal coherence: still separated along last step's axis?
    if (state.sep_body >= 0) {
        const PolygonView& a = state.sep_body == 0 ? pi : pj;
        const PolygonView& b = state.sep_body == 0 ? pj : pi;
        if (state.sep_edge < a.n && separation(a, state.sep_edge, b) > alert) return 0;
    }

    // 1. Global SAT over the edge normals of both polygons. Last step's reference edge first: its
    //    separation is the hysteresis' reference and a floor for skipping edges.
    double s_old = -infinity;
    const int watch_i = state.ref_body == 0 && state.ref_edge < pi.n ? state.ref_edge : -1;
    const int watch_j = state.ref_body == 1 && state.ref_edge < pj.n ? state.ref_edge : -1;
    Axis ai, aj;
    bool reference_certified = false; // then s_best below is a placeholder
    if constexpr (Padded) {
        const double clock = pi.soa[soa_clock] + pj.soa[soa_clock];
        // False without clocks (NaN), without a certificate, or past its expiry.
        bool certified = certificate != nullptr && clock < certificate->expiry;
        const int ref_id = state.ref_body * soa_width + state.ref_edge; // < 0: none
        if (certified && state.ref_body >= 0 && clock < certificate->reference_expiry &&
            certificate->reference == ref_id) {
            // Last step's reference edge is still the larger candidate and within alert
            // (ShadowCertificate::reference): the answer needs neither value. What stands for
            // the separation below is a placeholder within alert, which only the reference
            // edge's choice reads; the deep fallback, which needs the value, evaluates it.
            reference_certified = true;
            ai = ref_id < soa_width ? Axis{alert, ref_id} : Axis{};
            aj = ref_id < soa_width ? Axis{} : Axis{alert, ref_id - soa_width};
        } else if (certified) {
            // Only the two candidates can hold the largest separation (ShadowCertificate):
            // their exact values decide as the full search would.
            const CandidateSeparations cs = candidate_separations(pi.soa, pj.soa, *certificate);
            const int c0 = cs.c0, c1 = cs.c1;
            const double v0 = cs.v0, v1 = cs.v1;
            certified = !(v0 > alert) && !(v1 > alert); // else the full search's first axis
            // The other side gets none, which is below the larger, as every skipped edge is.
            const int cb = cs.larger();
            const double vb = cs.larger_value();
            ai = cb < soa_width ? Axis{vb, cb} : Axis{};
            aj = cb < soa_width ? Axis{} : Axis{vb, cb - soa_width};
            if (certified)
                certificate->certify_reference(cb, vb, cs.other_value(), clock, alert,
                                               coordinate_scale(pi.soa, pj.soa));
            const int watch = watch_i >= 0 ? watch_i : watch_j >= 0 ? soa_width + watch_j : -1;
            if (watch >= 0)
                s_old = watch == c0    ? v0
                        : watch == c1  ? v1
                        : watch_i >= 0 ? separation(pi, watch_i, pj)
                                       : separation(pj, watch_j, pi);
        }
        if (!certified) {
            // Every edge of both (a padding edge repeats edge 0, which wins the tie): the
            // brute-force answer, no branches.
            double s12[2 * soa_width];
            double* si = s12;
            double* sj = s12 + soa_width;
            separations_soa(pi.soa, pj.soa, si);
            separations_soa(pj.soa, pi.soa, sj);
            if (watch_i >= 0) s_old = si[watch_i];
            if (watch_j >= 0) s_old = sj[watch_j];
            if (certificate != nullptr) certificate->drop();
            ai = pick_axis(si, alert);
            if (ai.s > alert) {
                state.sep_body = 0;
                state.sep_edge = static_cast<std::int16_t>(ai.edge);
                return 0;
            }
            aj = pick_axis(sj, alert);
            if (!(aj.s > alert) && certificate != nullptr)
                certify(s12, ai.s >= aj.s ? ai.edge : soa_width + aj.edge, clock, alert, pi.soa,
                        pj.soa, *certificate);
        }
    } else {
        if (watch_i >= 0) s_old = separation(pi, watch_i, pj);
        if (watch_j >= 0) s_old = separation(pj, watch_j, pi);
        // Floors at most alert: an edge skipped is then never one the brute force would have
        // stopped at either, so the cached separating axis is the same too.
        const double floor_old = std::min(s_old, alert);
        ai = best_axis(pi, pj, alert, watch_i, s_old, watch_i >= 0 ? floor_old : -infinity);
        if (ai.s > alert) {
            state.sep_body = 0;
            state.sep_edge = static_cast<std::int16_t>(ai.edge);
            return 0;
        }
        // An edge of j below ai.s changes nothing: i's edge is chosen on ties, and s_best is ai.s.
        aj = best_axis(pj, pi, alert, watch_j, s_old,
                       std::max(ai.s, watch_j >= 0 ? floor_old : -infinity));
    }
    if (aj.s > alert) {
        state.sep_body = 1;
        state.sep_edge = static_cast<std::int16_t>(aj.edge);
        return 0;
    }
    state.sep_body = -1;
    double s_best = std::max(ai.s, aj.s);

    // 2. Reference edge, with hysteresis: keep last step's unless clearly worse.
    int rb = ai.s >= aj.s ? 0 : 1;
    int rk = rb == 0 ? ai.edge : aj.edge;
    if (state.ref_body >= 0 && (state.ref_body != rb || state.ref_edge != rk)) {
        const PolygonView& old = state.ref_body == 0 ? pi : pj;
        const double eps_h = hysteresis >= 0.0
                                 ? hysteresis
                                 : hysteresis_rel * length_at<Padded>(rb == 0 ? pi : pj, rk);
        if (state.ref_edge < old.n && s_old >= s_best - eps_h) {
            rb = state.ref_body;
            rk = state.ref_edge;
        }
    }
    state.ref_body = static_cast<std::int8_t>(rb);
    state.ref_edge = static_cast<std::int16_t>(rk);

    const PolygonView& R = rb == 0 ? pi : pj; // owner of the reference edge
    const PolygonView& I = rb == 0 ? pj : pi; // owner of the incident edge
    const bool ref_is_i = rb == 0;
    const int rk1 = next(rk, R.n);
    const Vec2 n = normal_at<Padded>(R, rk);
    const Vec2 a = vertex_at<Padded>(R, rk);
    const double L = length_at<Padded>(R, rk);
    const Vec2 t = perp(n); // (b - a) / L for a CCW polygon

    // 3. Incident edge: the most anti-parallel normal (ties: lower index).
    int e = -1;
    if constexpr (Padded) { // the largest of -n.N_m over the padded block (padding: edge 0's)
        // Each -n.N_m moves by at most the turn of both polygons: while they have turned by
        // less than half the gap to the runner-up, last search's edge is still the largest.
        const double turn = pi.soa[soa_clock + 1] + pj.soa[soa_clock + 1];
        const int ref_id = rb * soa_width + rk;
        e = padded_incident_edge(I.soa, I.n, n.x, n.y, ref_id, turn, certificate);
    }
    if (e < 0) {
        e = 0;
        double dmin = dot(n, normal_at<Padded>(I, 0));
        for (int m = 1; m < I.n; ++m) {
            const double d = dot(n, normal_at<Padded>(I, m));
            if (d < dmin) {
                dmin = d;
                e = m;
            }
        }
    }
    const int e1 = next(e, I.n);
    const Vec2 p = vertex_at<Padded>(I, e), q = vertex_at<Padded>(I, e1);
    const Vec2 ne = normal_at<Padded>(I, e);
    const double sp = dot(t, p - a), sq = dot(t, q - a);

    // 4. Common segment [lo, hi] in the reference edge's coordinate s = t.(x - a).
    const bool q_low = sq <= sp;
    const int v_lo = q_low ? e1 : e, v_hi = q_low ? e : e1;
    const double s_lo = q_low ? sq : sp, s_hi = q_low ? sp : sq;
    const double eps_s = 1e-9 * L;

    int count = 0;
    int positive = 0;
    // A point: vertex `inc_feature` of I on edge `ref_feature` of R (edge_on_ref), or vertex
    // `ref_feature` of R on edge `inc_feature` of I. nf is an outward normal of R (nf_of_ref) or
    // of I: it points from its owner towards the other polygon.
    const auto emit = [&](Vec2 x, Vec2 nf, bool nf_of_ref, double h, bool edge_on_ref,
                          int ref_feature, int inc_feature, bool fallback) {
        const std::uint32_t f_ref =
            edge_on_ref ? edge_feature(ref_feature) : vertex_feature(ref_feature);
        const std::uint32_t f_inc =
            edge_on_ref ? vertex_feature(inc_feature) : edge_feature(inc_feature);
        ShadowPoint& o = out[count++];
        o.x = x;
        o.n = nf_of_ref == ref_is_i ? nf : -nf;
        o.h = h;
        o.id = ref_is_i ? feature_pair(f_ref, f_inc) : feature_pair(f_inc, f_ref);
        o.fallback = fallback;
        if (h > 0.0) ++positive;
    };

    // 5. Each end: an incident vertex on the reference edge (inclusive side tests), or a reference
    //    vertex (clipped end) on the incident edge.
    const bool empty = std::max(0.0, s_lo) > std::min(L, s_hi) + eps_s;
    if (!empty) {
        for (int end = 0; end < 2; ++end) {
            const bool low = end == 0;
            const double s_inc = low ? s_lo : s_hi;
            const bool inside = low ? s_inc >= -eps_s : s_inc <= L + eps_s;
            if (inside) { // incident vertex on the reference edge: same in both modes
                const int vk = low ? v_lo : v_hi;
                const Vec2 v = vertex_at<Padded>(I, vk);
                const double h = dot(n, a - v);
                if (h > -alert) emit(v + (0.5 * h) * n, n, true, h, true, rk, vk, false);
            } else { // reference vertex a (s = 0) or b (s = L) against the incident edge
                const int vk = low ? rk : rk1;
                const Vec2 v = vertex_at<Padded>(R, vk);
                if (mode == NormalMode::vertex_edge) {
                    const double h = dot(ne, p - v);
                    if (h > -alert) emit(v + (0.5 * h) * ne, ne, false, h, false, vk, e, false);
                } else {
                    const double s_end = low ? 0.0 : L;
                    const double ds = sq - sp;
                    const double w = std::abs(ds) > 1e-300 ? (s_end - sp) / ds : 0.5;
                    const Vec2 X = p + w * (q - p);
                    const double h = dot(n, a - X);
                    if (h > -alert) emit(X + (0.5 * h) * n, n, true, h, false, vk, e, false);
                }
            }
        }
    }

    // 6. Fallback: SAT found penetration but no end penetrates (deep overlap, or the incident
    //    edge's shadow misses the reference edge). One point at I's deepest vertex along n.
    if (positive == 0 && reference_certified) // the true value: the reference edge's
        s_best =
            rb == 0 ? separation_across(pi.soa, rk, pj.soa) : separation_across(pj.soa, rk, pi.soa);
    if (s_best < 0.0 && positive == 0) {
        int deepest = 0;
        double hmax = -infinity;
        for (int w = 0; w < I.n; ++w) {
            const double h = dot(n, a - vertex_at<Padded>(I, w));
            if (h > hmax) {
                hmax = h;
                deepest = w;
            }
        }
        const Vec2 v = vertex_at<Padded>(I, deepest);
        emit(v + (0.5 * hmax) * n, n, true, hmax, true, rk, deepest, true);
    }

    const ContactType type = positive >= 2 ? ContactType::edge_edge : ContactType::corner_edge;
    // All four slots, unconditionally (a loop over the count costs more): a slot past the count
    // is unread, and one within it always gets the type (the fourth point, of a polygon with
    // four vertices within alert, kept the type of an earlier call's).
    out[0].type = out[1].type = out[2].type = out[3].type = type;
    return count;
}

} // namespace

int collide(const PolygonView& pi, const PolygonView& pj, ShadowState& state, double alert,
            NormalMode mode, ShadowPoint out[4], double hysteresis,
            ShadowCertificate* certificate) {
    return pi.soa != nullptr && pj.soa != nullptr
               ? collide_pair<true>(pi, pj, state, alert, mode, out, hysteresis, certificate)
               : collide_pair<false>(pi, pj, state, alert, mode, out, hysteresis, nullptr);
}

int search_incident_edge(const double* I, int nI, double nx, double ny, int ref_id, double turn,
                         ShadowCertificate* certificate) {
    double d[soa_width];
    for (int m = 0; m < soa_width; ++m)
        d[m] = -(nx * I[2 * soa_width + m] + ny * I[3 * soa_width + m]);
    const int e = first_largest(d);
    if (certificate != nullptr && e >= 0) {
        double runner_up = -infinity;
        for (int m = 0; m < nI; ++m)
            if (m != e) runner_up = std::max(runner_up, d[m]);
        certificate->incident_of = static_cast<std::int8_t>(ref_id);
        certificate->incident = static_cast<std::int8_t>(e);
        // NaN turns (no clocks) never certify; rounding: d is O(1).
        certificate->incident_expiry =
            turn + 0.5 * (d[e] - runner_up) - 1e-12 * (1.0 + std::abs(turn));
    }
    return e;
}

void pad_soa(double* out, int n) {
    for (int k = n; k < soa_width; ++k) {
        out[k] = out[0];
        out[soa_width + k] = out[soa_width];
        out[2 * soa_width + k] = out[2 * soa_width];
        out[3 * soa_width + k] = out[3 * soa_width];
        out[4 * soa_width + k] = 0.0;
    }
    for (int k = 5 * soa_width; k < soa_stride; ++k) out[k] = 0.0;
    out[soa_clock] = out[soa_clock + 1] = std::numeric_limits<double>::quiet_NaN(); // no clocks
}

void write_soa(const Vec2* vertex, const Vec2* normal, const double* length, int n, double* out) {
    for (int k = 0; k < n; ++k) set_soa_edge(out, k, vertex[k], normal[k], length[k]);
    pad_soa(out, n);
}

int collide_wall(const PolygonView& pi, Vec2 wall_point, Vec2 wall_normal, double alert,
                 ShadowPoint out[4]) {
    const double c = dot(wall_normal, wall_point);
    if (pi.soa != nullptr) {
        // A padded polygon: the depths of all its vertices at once, with no branch on which are
        // within alert (the loop below mispredicts on each one that is). With at most four
        // within alert its points are those vertices in order, as the loop would find them.
        const double* b = pi.soa;
        double h[soa_width];
        unsigned within = 0;
        for (int k = 0; k < soa_width; ++k) {
            h[k] = c - (wall_normal.x * b[k] + wall_normal.y * b[soa_width + k]);
            within |= static_cast<unsigned>(h[k] > -alert) << k;
        }
        within &= (1u << pi.n) - 1u; // not the padding's copies of vertex 0
        if (std::popcount(within) <= 4) {
            int count = 0, positive = 0;
            for (unsigned m = within; m != 0; m &= m - 1) {
                const int k = std::countr_zero(m);
                ShadowPoint& o = out[count++];
                o.x = Vec2{b[k], b[soa_width + k]} + (0.5 * h[k]) * wall_normal;
                o.n = -wall_normal;
                o.h = h[k];
                o.id = feature_pair(vertex_feature(k), edge_feature(0));
                o.fallback = false;
                positive += h[k] > 0.0 ? 1 : 0;
            }
            const ContactType type =
                positive >= 2 ? ContactType::edge_edge : ContactType::corner_edge;
            out[0].type = out[1].type = out[2].type = out[3].type = type;
            return count;
        }
    }
    int count = 0;
    for (int k = 0; k < pi.n; ++k) {
        const double h = c - dot(wall_normal, vertex_at(pi, k));
        if (!(h > -alert)) continue;
        int slot = count;
        if (count == 4) { // keep the four deepest (ties: lower index)
            slot = 0;
            for (int m = 1; m < 4; ++m)
                if (out[m].h < out[slot].h) slot = m;
            if (!(h > out[slot].h)) continue;
        } else {
            ++count;
        }
        ShadowPoint& o = out[slot];
        o.x = vertex_at(pi, k) + (0.5 * h) * wall_normal;
        o.n = -wall_normal;
        o.h = h;
        o.id = feature_pair(vertex_feature(k), edge_feature(0));
        o.fallback = false;
    }
    int positive = 0;
    for (int k = 0; k < count; ++k) positive += out[k].h > 0.0 ? 1 : 0;
    const ContactType type = positive >= 2 ? ContactType::edge_edge : ContactType::corner_edge;
    // All four slots, unconditionally (a loop over the count costs more): a slot past the count
    // is unread, and one within it always gets the type (the fourth point, of a polygon with
    // four vertices within alert, kept the type of an earlier call's).
    out[0].type = out[1].type = out[2].type = out[3].type = type;
    return count;
}

} // namespace granula
