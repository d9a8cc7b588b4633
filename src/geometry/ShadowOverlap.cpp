#include "geometry/ShadowOverlap.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace granula {

namespace {

constexpr double infinity = std::numeric_limits<double>::infinity();

struct Axis {
    double s = -infinity; ///< separation: min over the other polygon's vertices of N.(w - v_k)
    int edge = 0;
};

/// Separation of b's vertices from edge k of a.
inline double separation(const PolygonView& a, int k, const PolygonView& b) {
    const Vec2 nk = a.normal[k];
    double m = dot(nk, b.vertex[0]);
    for (int w = 1; w < b.n; ++w) m = std::min(m, dot(nk, b.vertex[w]));
    return m - dot(nk, a.vertex[k]);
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
            if (prune &&
                dot(a.normal[k], d) - a.offset[k] - b.inradius + margin < std::max(best.s, floor))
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

inline int next(int k, int n) {
    return k + 1 == n ? 0 : k + 1;
}

} // namespace

int collide(const PolygonView& pi, const PolygonView& pj, ShadowState& state, double alert,
            NormalMode mode, ShadowPoint out[4], double hysteresis) {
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
    if (watch_i >= 0) s_old = separation(pi, watch_i, pj);
    if (watch_j >= 0) s_old = separation(pj, watch_j, pi);
    // Floors at most alert: an edge skipped is then never one the brute force would have stopped
    // at either, so the cached separating axis is the same too.
    const double floor_old = std::min(s_old, alert);
    const Axis ai = best_axis(pi, pj, alert, watch_i, s_old, watch_i >= 0 ? floor_old : -infinity);
    if (ai.s > alert) {
        state.sep_body = 0;
        state.sep_edge = static_cast<std::int16_t>(ai.edge);
        return 0;
    }
    // An edge of j below ai.s changes nothing: i's edge is chosen on ties, and s_best is ai.s.
    const Axis aj = best_axis(pj, pi, alert, watch_j, s_old,
                              std::max(ai.s, watch_j >= 0 ? floor_old : -infinity));
    if (aj.s > alert) {
        state.sep_body = 1;
        state.sep_edge = static_cast<std::int16_t>(aj.edge);
        return 0;
    }
    state.sep_body = -1;
    const double s_best = std::max(ai.s, aj.s);

    // 2. Reference edge, with hysteresis: keep last step's unless clearly worse.
    int rb = ai.s >= aj.s ? 0 : 1;
    int rk = rb == 0 ? ai.edge : aj.edge;
    if (state.ref_body >= 0 && (state.ref_body != rb || state.ref_edge != rk)) {
        const PolygonView& old = state.ref_body == 0 ? pi : pj;
        const double eps_h =
            hysteresis >= 0.0 ? hysteresis : hysteresis_rel * (rb == 0 ? pi : pj).length[rk];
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
    const Vec2 n = R.normal[rk];
    const Vec2 a = R.vertex[rk];
    const double L = R.length[rk];
    const Vec2 t = perp(n); // (b - a) / L for a CCW polygon

    // 3. Incident edge: the most anti-parallel normal (ties: lower index).
    int e = 0;
    double dmin = dot(n, I.normal[0]);
    for (int m = 1; m < I.n; ++m) {
        const double d = dot(n, I.normal[m]);
        if (d < dmin) {
            dmin = d;
            e = m;
        }
    }
    const int e1 = next(e, I.n);
    const Vec2 p = I.vertex[e], q = I.vertex[e1];
    const Vec2 ne = I.normal[e];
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
                const Vec2 v = I.vertex[vk];
                const double h = dot(n, a - v);
                if (h > -alert) emit(v + (0.5 * h) * n, n, true, h, true, rk, vk, false);
            } else { // reference vertex a (s = 0) or b (s = L) against the incident edge
                const int vk = low ? rk : rk1;
                const Vec2 v = R.vertex[vk];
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
    if (s_best < 0.0 && positive == 0) {
        int deepest = 0;
        double hmax = -infinity;
        for (int w = 0; w < I.n; ++w) {
            const double h = dot(n, a - I.vertex[w]);
            if (h > hmax) {
                hmax = h;
                deepest = w;
            }
        }
        const Vec2 v = I.vertex[deepest];
        emit(v + (0.5 * hmax) * n, n, true, hmax, true, rk, deepest, true);
    }

    const ContactType type = positive >= 2 ? ContactType::edge_edge : ContactType::corner_edge;
    for (int k = 0; k < count; ++k) out[k].type = type;
    return count;
}

int collide_wall(const PolygonView& pi, Vec2 wall_point, Vec2 wall_normal, double alert,
                 ShadowPoint out[4]) {
    const double c = dot(wall_normal, wall_point);
    int count = 0;
    for (int k = 0; k < pi.n; ++k) {
        const double h = c - dot(wall_normal, pi.vertex[k]);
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
        o.x = pi.vertex[k] + (0.5 * h) * wall_normal;
        o.n = -wall_normal;
        o.h = h;
        o.id = feature_pair(vertex_feature(k), edge_feature(0));
        o.fallback = false;
    }
    int positive = 0;
    for (int k = 0; k < count; ++k) positive += out[k].h > 0.0 ? 1 : 0;
    const ContactType type = positive >= 2 ? ContactType::edge_edge : ContactType::corner_edge;
    for (int k = 0; k < count; ++k) out[k].type = type;
    return count;
}

} // namespace granula
