#pragma once
// Narrow phase for convex polygons: Moreau's shadow overlap, done as a global separating-axis
// search (doc/model/polygon-contact.md).
//
// Physics. For two convex polygons the shadow overlap along a direction u is
//   O(u) = max_{a in A} u.a - min_{b in B} u.b,
// and its minimum over u (the penetration depth) lies on an edge normal of one of the two
// polygons. Along an edge normal N_k of A, O(N_k) = -s_k with s_k = min_b N_k.(b - v_k) the SAT
// separation, so the contact normal is the edge normal with the LARGEST separation over the edges
// of both polygons. That edge is the reference edge; the edge of the other polygon whose normal is
// most anti-parallel to it is the incident edge. The shadow of the incident edge on the reference
// edge (clipping in the reference edge's tangential coordinate) is the common segment; each of its
// two ends is a vertex of one polygon lying on an edge of the other ("vertex-edge sub-contact"):
//   - 1 end with h > 0 : corner-edge (CE);  2 ends with h > 0 : edge-edge (EE).
//   - Mode B' (NormalMode::vertex_edge, default): the end's overlap is the depth of that vertex
//     behind that edge, measured along that edge's outward normal; the force k h along that
//     normal is exactly -grad(k h^2 / 2), so the model conserves energy.
//   - Mode A (NormalMode::common): one common normal n (the reference edge's) for both ends,
//     h = n.(a - X) with X the incident-edge point at the end (LMGC90's choice).
// Ends with -alert < h <= 0 are returned too, so that their ids exist before force appears; the
// caller applies force only for h > 0. Deep overlaps whose clipping leaves no penetrating end get
// one fallback point at the incident polygon's deepest vertex (never "no contact" when SAT found
// penetration).
//
// Conventions. Polygons are CCW, world frame, with outward unit edge normals; edge k runs from
// vertex k to vertex k+1. The pair is (i, j), i the lower tag: every normal points from i to j
// whatever polygon is the reference, and a point's force on j is +k h n (on i, -k h n).
// A point's id is the canonical feature pair (feature on i, feature on j), a feature being
// "vertex k" or "edge k": it does not change when the reference edge passes from one polygon to
// the other. For a wall, the polygon is i and the wall is j (its single feature is edge 0).
//
// Cost: no allocation, no virtual call, no trigonometry. Hexagon-hexagon in contact is a SAT over
// the edges of both (2 x 36 dot products by brute force; with PolygonView::offset, an edge that
// the centre-distance bound rules out costs one dot product instead of six, typically 8 of the
// 12), plus ~60 flops; a pair separated along last step's axis costs one edge (6 dot products).
// With padded blocks (PolygonView::soa, polygons of <= 6 vertices) all 72 are evaluated, two at
// a time with SSE2 and without branches, and the pair reads only the two blocks: on the packed
// hexagon scene that is cheaper than the pruned loop, whose cost is mispredicted branches and
// cache misses on five arrays per polygon, not arithmetic.
// Certificates (padded blocks with motion clocks, set_soa_clock): a full search also records the
// two largest separations' edges and the gap to the third; each separation changes by at most
// the grains' motion, which their clocks add up, so until the clocks have advanced by half that
// gap only the two candidates can hold the largest separation, and the search evaluates them
// alone (12 dot products). The answer is the full search's, bit for bit: the skipped edges are
// provably below both. In a dense packing nearly every contacting pair runs on one. The incident
// edge is certified the same way against the polygons' turn (ShadowCertificate::incident), and
// the larger candidate against the other and alert (ShadowCertificate::reference): while it is
// last step's reference edge, no edge is evaluated at all.
// Measured figures: doc/validation/benchmark.md (polygons).
#include "contact/ContactTable.h"
#include "core/Vec2.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

namespace granula {

/// A convex polygon as the narrow phase sees it: world-frame data cached once per step per grain.
struct PolygonView {
    const Vec2* vertex = nullptr;   ///< n vertices, CCW, world frame
    const Vec2* normal = nullptr;   ///< outward unit normal of edge k (vertex k -> k+1)
    const double* length = nullptr; ///< length of edge k
    int n = 0;
    Vec2 centre; ///< centroid (torque reference of the caller; the bound below)
    /// Optional, both or neither (a caller that caches them per grain saves most of the SAT):
    /// offset[k] = normal[k].(vertex[k] - centre), and inradius = min_k offset[k], the largest
    /// disc about the centre inside the polygon. They bound edge k's separation from the
    /// centres alone, s_k <= normal[k].(c_other - centre) - offset[k] - inradius_other, so that
    /// edges which cannot hold the largest separation are skipped; the result is unchanged.
    const double* offset = nullptr;
    double inradius = 0.0;
    /// Optional: the polygon as structure of arrays padded to soa_width (write_soa), for n <=
    /// soa_width. With both views carrying it the SAT evaluates every edge as fixed-size,
    /// branch-free loops the compiler vectorises, instead of the pruned loop above, whose
    /// data-dependent branches mispredict; the result is the same bit for bit.
    const double* soa = nullptr;
};

/// Width of the padded structure-of-arrays polygon (hexagons: no padding).
inline constexpr int soa_width = 6;
/// Doubles per padded polygon: x, y of the vertices, x, y of the edge normals and the edge
/// lengths (each soa_width long), then the motion clocks (soa_clock: distance, then turn): 32, so
/// that a caller aligning blocks to 64 bytes keeps each on 4 cache lines (the pair loop waits on
/// the partner's lines: the edge offsets normal[k].vertex[k], which a block once held too, are
/// recomputed from the same doubles, the same value bit for bit, instead of read).
inline constexpr int soa_clock = 5 * soa_width;
inline constexpr int soa_stride = (5 * soa_width + 2 + 7) / 8 * 8;

/// Sets the motion clocks of a padded block (after pad_soa, which leaves them NaN: no clock).
/// `clock` is a length that grows, step after step, by at least how far the polygon's
/// separation from any neighbour can have changed: for a grain at x, angle theta, size s with
/// bounding radius r (shape radius rho = r / s), over a step,
///   |dx| + |dtheta| (r + 4 r_max + alert) + |ds| rho,
/// r_max the largest bounding radius, provided every pair the grain is collided with is within
/// its bounding circles plus alert at both ends of the step. `turn` grows by |dtheta| (how far
/// any of its edge normals can have turned). A caller that provides clocks must drop a pair's
/// ShadowCertificate when that does not hold (a pair it skipped).
inline void set_soa_clock(double* out, double clock, double turn) {
    out[soa_clock] = clock;
    out[soa_clock + 1] = turn;
}

/// Writes the padded structure of arrays of a polygon of n <= soa_width vertices to out
/// (soa_stride doubles). Padding: copies of vertex 0 and of edge 0's normal (a minimum over
/// vertices is unchanged; a padding edge's separation is edge 0's, and the searches take the
/// first of equals, so edge 0 and never its copy). With it,
/// collide() reads the polygon from the block only (vertex, normal and length may then be null).
void write_soa(const Vec2* vertex, const Vec2* normal, const double* length, int n, double* out);

/// Edge k of a padded block (what write_soa writes for a real edge), for a caller that computes
/// the world-frame polygon straight into the block.
inline void set_soa_edge(double* out, int k, Vec2 vertex, Vec2 normal, double length) {
    out[k] = vertex.x;
    out[soa_width + k] = vertex.y;
    out[2 * soa_width + k] = normal.x;
    out[3 * soa_width + k] = normal.y;
    out[4 * soa_width + k] = length;
}
/// The padding of a block whose edges 0..n-1 are set (write_soa's, see there).
void pad_soa(double* out, int n);

/// How the overlap and the force direction of an end of the common segment are measured.
enum class NormalMode : std::uint8_t {
    vertex_edge, ///< Mode B' (default): along the normal of the edge the vertex touches
    common,      ///< Mode A: along the reference edge's normal, for both ends (LMGC90)
};

/// Per-pair persistent state (keep one per pair of grains, in the pair's (i, j) order).
struct ShadowState {
    std::int8_t sep_body = -1; ///< last separating axis: -1 none, 0 an edge of i, 1 an edge of j
    std::int8_t ref_body = -1; ///< last reference edge: -1 none, 0 on i, 1 on j
    std::int16_t sep_edge = 0;
    std::int16_t ref_edge = 0;

    void reset() { *this = ShadowState{}; }
};

/// Per-pair certificate of the search (padded polygons with motion clocks, set_soa_clock): while
/// the sum of the two grains' clocks is below expiry, no edge but the two candidates (0-5: edges
/// of i, 6-11: edges of j) can hold the largest separation, so only they are evaluated; the
/// answer is the full search's. Kept beside ShadowState (optional: collide() without one
/// searches in full every step).
struct ShadowCertificate {
    std::int8_t candidate[2] = {0, 0};
    /// The incident edge found for reference edge `incident_of` (0-11 as the candidates): while
    /// the two turn clocks are below incident_expiry it is still the most anti-parallel one.
    std::int8_t incident_of = -1;
    std::int8_t incident = 0;
    /// The larger candidate (0-11) when the two were last evaluated: while the two clocks are
    /// below reference_expiry (and expiry) it is still the larger, by a margin, and the pair is
    /// not separated by more than alert, so neither candidate need be evaluated
    /// (collide_certified, src/geometry/CertifiedShadow.h).
    std::int8_t reference = -1;
    double expiry = -std::numeric_limits<double>::infinity();
    double incident_expiry = -std::numeric_limits<double>::infinity();
    double reference_expiry = -std::numeric_limits<double>::infinity();

    void drop() {
        expiry = -std::numeric_limits<double>::infinity();
        incident_expiry = -std::numeric_limits<double>::infinity();
        reference_expiry = -std::numeric_limits<double>::infinity();
    }
    /// Records the candidates' evaluation: `larger` (0-11) with separation s_larger, the other
    /// with s_other (<= s_larger), both at the clocks' sum `clock`. Each separation moves by at
    /// most the clocks' advance d, so `larger` stays the larger while d < (s_larger - s_other)/2
    /// and stays within alert while d < alert - s_larger. `scale`: the coordinates' magnitude,
    /// for the rounding margin (that of the candidates' expiry).
    void certify_reference(int larger, double s_larger, double s_other, double clock, double alert,
                           double scale) {
        const double room = std::min(0.5 * (s_larger - s_other), alert - s_larger);
        reference = static_cast<std::int8_t>(larger);
        reference_expiry = clock + room - (1e-13 * (scale + std::abs(clock)) + 1e-9 * room);
    }
};

/// One end of the common segment (or the fallback point).
struct ShadowPoint {
    Vec2 x;               ///< middle of the overlap, world frame
    Vec2 n;               ///< unit normal from i to j (force on j is +k h n)
    double h = 0.0;       ///< overlap: > 0 penetration, in (-alert, 0] kept for id stability
    std::uint32_t id = 0; ///< canonical feature pair, see feature_pair()
    ContactType type = ContactType::corner_edge; ///< edge_edge when >= 2 points have h > 0
    bool fallback = false; ///< deepest-vertex fallback of a deep overlap (caller may count it)
};

// Feature ids: a feature is vertex k (2k) or edge k (2k + 1); the pair id is (on_i << 16) | on_j.
constexpr std::uint32_t vertex_feature(int k) {
    return static_cast<std::uint32_t>(k) << 1;
}
constexpr std::uint32_t edge_feature(int k) {
    return (static_cast<std::uint32_t>(k) << 1) | 1u;
}
constexpr std::uint32_t feature_pair(std::uint32_t on_i, std::uint32_t on_j) {
    return (on_i << 16) | (on_j & 0xffffu);
}
constexpr std::uint32_t feature_on_i(std::uint32_t id) {
    return id >> 16;
}
constexpr std::uint32_t feature_on_j(std::uint32_t id) {
    return id & 0xffffu;
}
constexpr bool feature_is_edge(std::uint32_t feature) {
    return (feature & 1u) != 0;
}
constexpr int feature_index(std::uint32_t feature) {
    return static_cast<int>(feature >> 1);
}
/// The id the same point has when the roles of i and j are exchanged.
constexpr std::uint32_t swapped_feature_pair(std::uint32_t id) {
    return feature_pair(feature_on_j(id), feature_on_i(id));
}

/// Default hysteresis: keep last step's reference edge while its separation is within
/// hysteresis_rel x (reference edge length) of the best one.
inline constexpr double hysteresis_rel = 1e-6;

/// Contact points of polygons i and j (at most 3; 2 except in a deep-overlap fallback).
/// alert >= 0: pairs separated by more than alert return 0 and cache the separating axis; ends
/// with h > -alert are returned. hysteresis < 0 means hysteresis_rel x the reference edge length;
/// 0 switches it off. Returns the number of points written to out.
/// certificate: optional (see ShadowCertificate); used and renewed when both views are padded.
int collide(const PolygonView& i, const PolygonView& j, ShadowState& state, double alert,
            NormalMode mode, ShadowPoint out[4], double hysteresis = -1.0,
            ShadowCertificate* certificate = nullptr);

/// Contact points of polygon i against a wall (an infinite line through wall_point, with unit
/// normal wall_normal pointing into the domain, i.e. towards the grains). The wall edge is the
/// reference edge and is unbounded, so every vertex of i with depth h > -alert is a vertex-edge
/// sub-contact: a flat face gives 2 points, a corner 1. Normals point from the polygon to the wall
/// (n = -wall_normal). At most 4 points (the deepest ones, should more vertices be within alert).
int collide_wall(const PolygonView& i, Vec2 wall_point, Vec2 wall_normal, double alert,
                 ShadowPoint out[4]);

} // namespace granula
