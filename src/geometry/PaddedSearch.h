#pragma once
// The computations on padded blocks (PolygonView::soa) that collide() and the pair kernel's
// shortcuts (CertifiedShadow.h) share, so that both compute the same values from the same
// doubles by the same operations, bit for bit. Inlined by force: GCC left some of them (and a
// lambda of one) as calls in the pair kernel, with its vector registers spilled around each.
#include "geometry/ShadowOverlap.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace granula {

/// normal[k].vertex[k] of a padded block: what set_soa_edge's dot(normal, vertex) was, the same
/// products and sum on the same doubles.
[[gnu::always_inline]] inline double edge_offset(const double* block, int k) {
    return block[2 * soa_width + k] * block[k] + block[3 * soa_width + k] * block[soa_width + k];
}

/// The SAT separation of padded polygon b's vertices from edge k of padded polygon a (> 0: apart
/// along that edge's normal): min over b's vertices of normal[k].w, less edge_offset (padding
/// repeats vertex 0: the minimum is unchanged). The same arithmetic as for unpadded polygons.
[[gnu::always_inline]] inline double padded_separation(const double* a, int k, const double* b) {
    const double nx = a[2 * soa_width + k], ny = a[3 * soa_width + k];
    double m = nx * b[0] + ny * b[soa_width];
    for (int w = 1; w < soa_width; ++w) m = std::min(m, nx * b[w] + ny * b[soa_width + w]);
    return m - edge_offset(a, k);
}

/// The first index of the largest of six values (the loop `if (v[k] > best)`), by a reduction
/// and one comparison against it: a dozen instructions instead of a chain of selects. -1 when
/// there is none (all NaN, or all -infinity: the loop's answer is then index 0 and -infinity).
[[gnu::always_inline]] inline int first_largest(const double v[soa_width]) {
#if defined(__SSE2__)
    static_assert(soa_width == 6);
    const __m128d a = _mm_loadu_pd(v), b = _mm_loadu_pd(v + 2), c = _mm_loadu_pd(v + 4);
    __m128d m = _mm_max_pd(_mm_max_pd(a, b), c);
    m = _mm_max_pd(m, _mm_unpackhi_pd(m, m));
    m = _mm_unpacklo_pd(m, m);
    const int mask = _mm_movemask_pd(_mm_cmpeq_pd(a, m)) |
                     (_mm_movemask_pd(_mm_cmpeq_pd(b, m)) << 2) |
                     (_mm_movemask_pd(_mm_cmpeq_pd(c, m)) << 4);
    return mask != 0 && v[__builtin_ctz(static_cast<unsigned>(mask))] >
                            -std::numeric_limits<double>::infinity()
               ? __builtin_ctz(static_cast<unsigned>(mask))
               : -1;
#else
    int best = -1;
    double top = -std::numeric_limits<double>::infinity();
    for (int k = 0; k < soa_width; ++k)
        if (v[k] > top) {
            top = v[k];
            best = k;
        }
    return best;
#endif
}

/// separation() of edge k of a against b (both padded), vectorised across b's vertices: the
/// same products and sums, and their minimum (the least value whatever the order; only the sign
/// of a zero minimum could differ, which no comparison sees).
[[gnu::always_inline]] inline double separation_across(const double* a, int k, const double* b) {
#if defined(__SSE2__)
    static_assert(soa_width == 6);
    const __m128d nx = _mm_set1_pd(a[2 * soa_width + k]), ny = _mm_set1_pd(a[3 * soa_width + k]);
    const auto along = [&](int w) {
        return _mm_add_pd(_mm_mul_pd(nx, _mm_loadu_pd(b + w)),
                          _mm_mul_pd(ny, _mm_loadu_pd(b + soa_width + w)));
    };
    __m128d m = _mm_min_pd(_mm_min_pd(along(0), along(2)), along(4));
    m = _mm_min_sd(m, _mm_unpackhi_pd(m, m));
    return _mm_cvtsd_f64(m) - edge_offset(a, k);
#else
    const double nx = a[2 * soa_width + k], ny = a[3 * soa_width + k];
    double m = nx * b[0] + ny * b[soa_width];
    for (int w = 1; w < soa_width; ++w) m = std::min(m, nx * b[w] + ny * b[soa_width + w]);
    return m - edge_offset(a, k);
#endif
}

/// The magnitude of two padded polygons' coordinates (rounding margins of the certificates).
[[gnu::always_inline]] inline double coordinate_scale(const double* a, const double* b) {
    return std::abs(a[0]) + std::abs(a[soa_width]) + std::abs(b[0]) + std::abs(b[soa_width]);
}

/// The two candidates' separations of a certified search (ShadowCertificate::candidate, 0-5:
/// edges of a, 6-11: edges of b).
struct CandidateSeparations {
    int c0, c1;
    double v0, v1;
    /// The larger: the lower index of the 12 on equals (i's edges first, as the full search).
    bool second() const { return v1 > v0 || (v1 == v0 && c1 < c0); }
    int larger() const { return second() ? c1 : c0; }
    double larger_value() const { return second() ? v1 : v0; }
    double other_value() const { return second() ? v0 : v1; }
};
[[gnu::always_inline]] inline CandidateSeparations
candidate_separations(const double* a, const double* b, const ShadowCertificate& certificate) {
    const auto value = [&](int c) __attribute__((always_inline)) {
        return c < soa_width ? separation_across(a, c, b) : separation_across(b, c - soa_width, a);
    };
    const int c0 = certificate.candidate[0], c1 = certificate.candidate[1];
    return {c0, c1, value(c0), value(c1)};
}

/// The search of padded_incident_edge (the certificate lapsed or absent): the most anti-parallel
/// edge normal of I, the certificate renewed. Out of line: the hot loops run it rarely, and
/// inlined, its loads would be hoisted into every pair.
int search_incident_edge(const double* I, int nI, double nx, double ny, int ref_id, double turn,
                         ShadowCertificate* certificate);

/// The incident edge of padded polygon I (nI vertices) for reference normal n: the most
/// anti-parallel edge normal, the first of equals (a padding edge ties with edge 0, which comes
/// first); -1 when there is none (NaN normals: the caller's loop decides). With a certificate,
/// the answer is certified against the two polygons' turn (ShadowCertificate::incident): last
/// search's edge while the turn is below incident_expiry (for reference edge ref_id, 0-11),
/// else the search, which renews it.
[[gnu::always_inline]] inline int padded_incident_edge(const double* I, int nI, double nx,
                                                       double ny, int ref_id, double turn,
                                                       ShadowCertificate* certificate) {
    // Each -n.N_m moves by at most the turn of both polygons: while they have turned by less
    // than half the gap to the runner-up, last search's edge is still the largest.
    if (certificate != nullptr && certificate->incident_of == ref_id &&
        turn < certificate->incident_expiry)
        return certificate->incident;
    return search_incident_edge(I, nI, nx, ny, ref_id, turn, certificate);
}

} // namespace granula
