#include "styles/pair/polygon_shadow.h"

#include "contact/PairForces.h"
#include "core/Binary.h"
#include "grains/Orientation.h"
#include "run/Simulation.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fmt/format.h>
#include <limits>
#if defined(__SSE2__)
#include <immintrin.h>
#endif

namespace granula {

namespace {

constexpr const char* style_name = "polygon/shadow";
constexpr std::uint32_t state_magic = 0x50534831u; // "PSH1": guards against a foreign buffer

/// The two columns hold the same values bit for bit (a size of -0 is not one of +0: the bounds
/// computed from either would differ).
template <class T> bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
    return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0;
}

/// Body-frame coordinates of world point x in a grain at c with rotation (cos, sin).
inline Vec2 to_body(Vec2 x, Vec2 c, Vec2 rot) {
    return rotate(x - c, rot.x, -rot.y);
}

/// Finds the previous spring of each penetrating point: exact feature pair first, then the
/// nearest unclaimed old spring within tol (ids change when edges slide past each other or
/// corners are exactly aligned; the point itself moved by O(h)). Returns the springs created.
inline int match_springs(const Spring* old, int nold, const ShadowPoint* pts, int count,
                         const Vec2* body, double tol, double* xi) {
    unsigned claimed = 0;
    bool matched[4] = {false, false, false, false};
    for (int k = 0; k < count; ++k) {
        xi[k] = 0.0;
        if (!(pts[k].h > 0.0)) continue;
        for (int m = 0; m < nold; ++m)
            if (!(claimed >> m & 1u) && old[m].feature == pts[k].id) {
                xi[k] = old[m].xi;
                claimed |= 1u << m;
                matched[k] = true;
                break;
            }
    }
    int created = 0;
    for (int k = 0; k < count; ++k) {
        if (matched[k] || !(pts[k].h > 0.0)) continue;
        double best = tol * tol;
        int pick = nold;
        for (int m = 0; m < nold; ++m) {
            if (claimed >> m & 1u) continue;
            const double d2 = norm2(old[m].body_point - body[k]);
            if (d2 < best) {
                best = d2;
                pick = m;
            }
        }
        if (pick < nold) {
            xi[k] = old[pick].xi;
            claimed |= 1u << pick;
        } else {
            ++created;
        }
    }
    return created;
}

/// match_springs' answer when it is the common one: the penetrating points carry, in order, the
/// features of the pair's inline springs of last step (which is what the search finds first, as
/// it takes the first unclaimed spring of a feature). False (xi untouched) otherwise.
inline bool match_in_order(const PolygonPairHistory::Record& r, const ShadowPoint* pts, int count,
                           double* xi) {
    if (r.springs > PolygonPairHistory::inline_springs) return false;
    int rank = 0;
    for (int k = 0; k < count; ++k) {
        if (!(pts[k].h > 0.0)) continue;
        if (rank >= r.springs || r.feature[rank] != pts[k].id) return false;
        ++rank;
    }
    rank = 0;
    for (int k = 0; k < count; ++k) {
        xi[k] = 0.0;
        if (pts[k].h > 0.0) xi[k] = r.xi[rank++];
    }
    return true;
}

void write_spring(BinaryWriter& w, int tag_i, int tag_j, const Spring& s) {
    w.value(tag_i);
    w.value(tag_j);
    w.value(s.feature);
    w.value(s.xi);
    w.value(s.body_point.x);
    w.value(s.body_point.y);
}

/// The body-frame edges of a shape of soa_width vertices, laid out as write_full_block reads them
/// (ShapeBlock: c a + s b is rotate()'s product, a negation being exact).
ShapeBlock body_block(const Shapes& shapes, const ShapeInfo& s) {
    ShapeBlock b;
    for (int k = 0; k < soa_width; ++k) {
        const Vec2 v = shapes.vertex[s.first + k], nrm = shapes.edge_normal[s.first + k];
        b.a[k] = v.x; // c x - s y
        b.b[k] = -v.y;
        b.a[soa_width + k] = v.y; // s x + c y, as c y + s x
        b.b[soa_width + k] = v.x;
        b.a[2 * soa_width + k] = nrm.x;
        b.b[2 * soa_width + k] = -nrm.y;
        b.a[3 * soa_width + k] = nrm.y;
        b.b[3 * soa_width + k] = nrm.x;
        b.length[k] = shapes.edge_length[s.first + k];
    }
    return b;
}

void write_shadow_state(BinaryWriter& w, int tag_i, int tag_j, const ShadowState& s) {
    w.value(tag_i);
    w.value(tag_j);
    w.value(s.sep_body);
    w.value(s.ref_body);
    w.value(s.sep_edge);
    w.value(s.ref_edge);
}

} // namespace

bool PolygonShadowPair::wide_kernel_available() {
#if defined(__x86_64__)
    return __builtin_cpu_supports("avx2");
#else
    return false;
#endif
}

PolygonShadowPair::PolygonShadowPair(Simulation& sim, const Args& args) : Pair(sim) {
    wide_kernel_ = wide_kernel_available();
    if (!args.empty())
        throw InputError("Illegal pair_style polygon/shadow command: unexpected '" + args[0] + "'");
}

void PolygonShadowPair::coeff(const Args& args) {
    NormalMode mode = mode_;
    double alert = alert_, hysteresis = hysteresis_;
    coeff_.parse(args, style_name, [&](std::size_t k, const Args& a) -> std::size_t {
        const std::string& w = a[k];
        if (w != "normal" && w != "alert" && w != "hysteresis")
            unknown_keyword(w, "pair_coeff for pair_style polygon/shadow",
                            "kn kt ktkn mu damping normal alert hysteresis");
        if (k + 1 >= a.size()) throw InputError("Missing value after '" + w + "'");
        const std::string& v = a[k + 1];
        if (w == "normal") {
            if (v == "edge")
                mode = NormalMode::vertex_edge;
            else if (v == "common")
                mode = NormalMode::common;
            else
                throw InputError("Unknown pair_coeff normal mode '" + v +
                                 "'. Valid modes are: edge common");
        } else if (w == "alert") {
            alert = parse_double(v, "alert distance");
            if (alert < 0) throw InputError("pair_coeff alert must be >= 0, not '" + v + "'");
        } else {
            hysteresis = parse_double(v, "hysteresis");
            if (hysteresis < 0)
                throw InputError("pair_coeff hysteresis must be >= 0, not '" + v + "'");
        }
        return 2;
    });
    mode_ = mode;
    alert_ = alert;
    hysteresis_ = hysteresis;
}

void PolygonShadowPair::reset_history() {
    history_.clear();
    wall_candidates_.invalidate();
    certificates_.clear();
    wall_history_.clear();
    builds_seen_ = -1;
    restore_pending_ = false;
    saved_springs_.clear();
    saved_states_.clear();
}

void PolygonShadowPair::init() {
    coeff_.check(style_name);
    size_buffers();
    init_step_ = sim_.step;
    setup_pending_ = true;
    deep_warned_ = false;
}

void PolygonShadowPair::size_buffers() {
    const Grains& g = sim_.grains;
    const Shapes& shapes = sim_.shapes;
    const std::size_t n = g.count();
    for (std::size_t i = 0; i < n; ++i) {
        const ShapeInfo& s = shapes[g.shape[i]];
        if (s.kind != ShapeKind::polygon)
            throw InputError(fmt::format("pair_style polygon/shadow cannot handle {} shape '{}' "
                                         "(grain {}): it takes polygons only; use pair_style "
                                         "clump for discs and clumps",
                                         s.kind == ShapeKind::disc ? "disc" : "clump", s.name,
                                         g.tag[i]));
    }
    mu_override_ = std::any_of(g.mu.begin(), g.mu.end(), [](double m) { return m >= 0.0; });
    vertex_first_.assign(n + 1, 0);
    for (std::size_t i = 0; i < n; ++i)
        vertex_first_[i + 1] = vertex_first_[i] + shapes[g.shape[i]].count;
    vertex_.resize(vertex_first_[n]);
    normal_.resize(vertex_first_[n]);
    length_.resize(vertex_first_[n]);
    offset_.resize(vertex_first_[n]);
    inradius_.resize(n);
    bound_.resize(n);
    shape_block_.assign(shapes.count(), ShapeBlock{});
    shape_radius_.resize(n);
    bounds_valid_ = false;
    all_full_blocks_ = std::all_of(g.shape.begin(), g.shape.end(),
                                   [&](int t) { return shapes[t].count == soa_width; });
    shortest_edge_.assign(shapes.count(), 1e300);
    for (std::size_t t = 0; t < shapes.count(); ++t) {
        const ShapeInfo& s = shapes[t];
        if (s.kind != ShapeKind::polygon) continue;
        for (int k = 0; k < s.count; ++k)
            shortest_edge_[t] = std::min(shortest_edge_[t], shapes.edge_length[s.first + k]);
        if (s.count == soa_width) shape_block_[t] = body_block(shapes, s);
    }
    soa_.resize(n);
    pair_grain_.resize(n);
    // Motion clocks restart (positions may have been set between runs): no certificate of a
    // narrow phase done before survives.
    clock_.assign(n, 0.0);
    turn_.assign(n, 0.0);
    clock_x_ = g.x;
    clock_theta_ = g.theta;
    clock_size_ = g.size;
    clock_sizes_current_ = true;
    clock_rmax_ = 0.0;
    for (std::size_t i = 0; i < n; ++i)
        clock_rmax_ = std::max(clock_rmax_, g.size[i] * shapes[g.shape[i]].bounding_radius);
    for (ShadowCertificate& c : certificates_) c.drop();
    wall_candidates_.invalidate(); // rows or walls may have been changed by the deck
}

std::size_t PolygonShadowPair::certified_pairs() const {
    const NeighborList& nl = sim_.neighbors;
    std::size_t count = 0;
    if (certificates_.size() != nl.pair_count() || clock_.size() != sim_.grains.count()) return 0;
    for (std::size_t i = 0; i + 1 < nl.first.size(); ++i)
        for (int p = nl.first[i]; p < nl.first[i + 1]; ++p)
            count += clock_[i] + clock_[nl.partner[p]] < certificates_[p].expiry ? 1 : 0;
    return count;
}

std::size_t PolygonShadowPair::reference_certified_pairs() const {
    const NeighborList& nl = sim_.neighbors;
    std::size_t count = 0;
    if (certificates_.size() != nl.pair_count() || clock_.size() != sim_.grains.count() ||
        history_.pairs() != nl.pair_count())
        return 0;
    for (std::size_t i = 0; i + 1 < nl.first.size(); ++i)
        for (int p = nl.first[i]; p < nl.first[i + 1]; ++p) {
            const ShadowCertificate& c = certificates_[p];
            const ShadowState& s = history_[static_cast<std::size_t>(p)].shadow;
            const double clock = clock_[i] + clock_[nl.partner[p]];
            count += clock < c.expiry && clock < c.reference_expiry && s.ref_body >= 0 &&
                             c.reference == s.ref_body * soa_width + s.ref_edge
                         ? 1
                         : 0;
        }
    return count;
}

namespace {

/// The motion clocks' arrays as raw pointers, for the refresh loop: through members the loop
/// would reload each base after its every store and call.
struct ClockArrays {
    double* clock;
    double* turn;
    Vec2* x;
    double* theta;
    double* size;
};

/// Grain i's motion clock (set_soa_clock) from its state now (x, theta, size; bound: its
/// bounding radius now); rho: its shape's bounding radius, arm: 4 r_max + alert.
inline void advance_clock(const ClockArrays& c, std::size_t i, Vec2 x, double theta, double size,
                          double bound, double rho, double arm) {
    const double r = std::max(bound, c.size[i] * rho);
    const double moved = norm(x - c.x[i]) + std::abs(theta - c.theta[i]) * (r + arm) +
                         std::abs(size - c.size[i]) * rho;
    c.clock[i] += moved * (1.0 + 1e-12); // rounding of the bound itself
    c.turn[i] += std::abs(theta - c.theta[i]) * (1.0 + 1e-12);
    c.x[i] = x;
    c.theta[i] = theta;
    c.size[i] = size;
}

#if defined(__x86_64__)
/// advance_clock for every grain, four at a time (AVX2, no FMA: each operation the scalar one's,
/// so the same clocks bit for bit; std::max(b, m) is maxpd(m, b), NaN and zeros included).
/// SizesFixed: every size is bit for bit the one of the last advance (c.size) and every bound is
/// that size times rho, so that r is the bound and the growth term adds +0 to a sum >= +0 (or
/// NaN): it is left out, with the sizes' two streams and rho's, and the same clocks bit for bit.
template <bool SizesFixed>
[[gnu::target("avx2")]] void
advance_clocks_avx2(const ClockArrays& c, const Vec2* x, const double* theta, const double* size,
                    const double* bound, const double* rho, double arm, std::size_t n) {
    static_assert(sizeof(Vec2) == 2 * sizeof(double), "x, y adjacent");
    const __m256d arm4 = _mm256_set1_pd(arm), grow = _mm256_set1_pd(1.0 + 1e-12);
    const __m256d magnitude = _mm256_castsi256_pd(_mm256_set1_epi64x(INT64_MAX));
    std::size_t i = 0;
    for (; i + 4 <= n; i += 4) {
        const __m256d x01 = _mm256_loadu_pd(&x[i].x), x23 = _mm256_loadu_pd(&x[i + 2].x);
        const __m256d d01 = _mm256_sub_pd(x01, _mm256_loadu_pd(&c.x[i].x));
        const __m256d d23 = _mm256_sub_pd(x23, _mm256_loadu_pd(&c.x[i + 2].x));
        // dx dx + dy dy of grains 0, 2, 1, 3, then in order
        const __m256d h = _mm256_hadd_pd(_mm256_mul_pd(d01, d01), _mm256_mul_pd(d23, d23));
        const __m256d dist = _mm256_sqrt_pd(_mm256_permute4x64_pd(h, 0xD8));
        const __m256d th = _mm256_loadu_pd(theta + i);
        const __m256d dth =
            _mm256_and_pd(_mm256_sub_pd(th, _mm256_loadu_pd(c.theta + i)), magnitude);
        __m256d moved;
        if constexpr (SizesFixed) {
            const __m256d r = _mm256_loadu_pd(bound + i);
            moved = _mm256_add_pd(dist, _mm256_mul_pd(dth, _mm256_add_pd(r, arm4)));
        } else {
            const __m256d sz = _mm256_loadu_pd(size + i);
            const __m256d old_size = _mm256_loadu_pd(c.size + i),
                          r_shape = _mm256_loadu_pd(rho + i);
            const __m256d dsz = _mm256_and_pd(_mm256_sub_pd(sz, old_size), magnitude);
            const __m256d r =
                _mm256_max_pd(_mm256_mul_pd(old_size, r_shape), _mm256_loadu_pd(bound + i));
            moved = _mm256_add_pd(_mm256_add_pd(dist, _mm256_mul_pd(dth, _mm256_add_pd(r, arm4))),
                                  _mm256_mul_pd(dsz, r_shape));
            _mm256_storeu_pd(c.size + i, sz);
        }
        _mm256_storeu_pd(c.clock + i,
                         _mm256_add_pd(_mm256_loadu_pd(c.clock + i), _mm256_mul_pd(moved, grow)));
        _mm256_storeu_pd(c.turn + i,
                         _mm256_add_pd(_mm256_loadu_pd(c.turn + i), _mm256_mul_pd(dth, grow)));
        _mm256_storeu_pd(&c.x[i].x, x01);
        _mm256_storeu_pd(&c.x[i + 2].x, x23);
        _mm256_storeu_pd(c.theta + i, th);
    }
    for (; i < n; ++i) advance_clock(c, i, x[i], theta[i], size[i], bound[i], rho[i], arm);
}
#endif

} // namespace

namespace {

using Quad = double __attribute__((vector_size(32)));

/// The world-frame edges of a full padded block (a hexagon's) from its shape's body-frame block:
/// what set_soa_edge(block, k, x + scale rotate(vertex), rotate(normal), scale length) writes,
/// the same operations on the same doubles (so the same values, bit for bit), four doubles of
/// the flat block per AVX2 instruction (two SSE2 ones in the baseline build). GCC does not
/// vectorise the plain loops by itself (it cannot rule out that the two blocks overlap).
[[gnu::always_inline]] inline void write_full_block(const ShapeBlock& b, Vec2 x, double c,
                                                    double sn, double scale, double* out) {
    static_assert(soa_width == 6,
                  "the vertices' x then y on three quads: x x x x, x x y y, y y y y");
    const Quad cc = {c, c, c, c}, ss = {sn, sn, sn, sn}, sc = {scale, scale, scale, scale};
    const Quad cx = {x.x, x.x, x.x, x.x}, cxy = {x.x, x.x, x.y, x.y}, cy = {x.y, x.y, x.y, x.y};
    // (memcpy: unaligned loads and stores of whole quads, no Quad crossing a call.)
    for (int q = 0; q < 6; ++q) {
        Quad a, bb;
        std::memcpy(&a, b.a + 4 * q, sizeof a);
        std::memcpy(&bb, b.b + 4 * q, sizeof bb);
        Quad r = cc * a + ss * bb; // normals: c a + s b
        if (q < 3)
            r = (q == 0 ? cx : q == 1 ? cxy : cy) + sc * r; // vertices: x + scale (c a + s b)
        std::memcpy(out + 4 * q, &r, sizeof r);
    }
    Quad len;
    std::memcpy(&len, b.length, sizeof len);
    len = sc * len;
    std::memcpy(out + 4 * soa_width, &len, sizeof len);
    out[4 * soa_width + 4] = scale * b.length[4];
    out[4 * soa_width + 5] = scale * b.length[5];
}

} // namespace

template <bool ClocksDone>
inline void PolygonShadowPair::refresh_loop(std::size_t begin, std::size_t end) {
    const Grains& g = sim_.grains;
    const Shapes& shapes = sim_.shapes;
    const double arm = refresh_arm_;
    const bool clocks = refresh_clocks_;
    // The loop's arrays in locals (see ClockArrays).
    const ClockArrays clock{clock_.data(), turn_.data(), clock_x_.data(), clock_theta_.data(),
                            clock_size_.data()};
    const Vec2* const x = g.x.data();
    const Vec2* const v = g.v.data();
    const double* const omega = g.omega.data();
    const double* const theta = g.theta.data();
    const double* const size = g.size.data();
    const int* const shape = g.shape.data();
    const double* const cosine = cos_.data();
    const double* const sine = sin_.data();
    const double* const bound = bound_.data();
    SoaBlock* const blocks = soa_.data();
    PairGrain* const pair_grain = pair_grain_.data();
    const ShapeBlock* const shape_block = shape_block_.data();
    for (std::size_t i = begin; i < end; ++i) {
        const ShapeInfo& s = shapes[shape[i]];
        const double c = cosine[i], sn = sine[i], scale = size[i];
        // Field by field: a PairGrain built whole is a temporary on the stack, then copied.
        PairGrain& pg = pair_grain[i];
        pg.x = x[i];
        pg.v = v[i];
        pg.omega = omega[i];
        pg.bound = bound[i];
        pg.vertices = s.count;
        if (s.count <= soa_width) {
            // Straight into the padded block, which is all the narrow phase and the walls read
            // of such a grain (the arrays below stay unwritten for it).
            double* block = blocks[i].value;
            if (s.count == soa_width) {
                // No padding but the tail, which only pad_soa writes, always to zero (and
                // resize zeroed).
                write_full_block(shape_block[shape[i]], x[i], c, sn, scale, block);
            } else {
                for (int k = 0; k < s.count; ++k)
                    set_soa_edge(block, k, x[i] + scale * rotate(shapes.vertex[s.first + k], c, sn),
                                 rotate(shapes.edge_normal[s.first + k], c, sn),
                                 scale * shapes.edge_length[s.first + k]);
                pad_soa(block, s.count);
            }
            if (clocks) {
                if constexpr (!ClocksDone)
                    advance_clock(clock, i, x[i], theta[i], scale, bound[i], s.bounding_radius,
                                  arm);
                set_soa_clock(block, clock.clock[i], clock.turn[i]);
            }
            continue;
        }
        double inradius = 1e300;
        int w = vertex_first_[i];
        for (int k = 0; k < s.count; ++k, ++w) {
            vertex_[w] = x[i] + scale * rotate(shapes.vertex[s.first + k], c, sn);
            normal_[w] = rotate(shapes.edge_normal[s.first + k], c, sn);
            length_[w] = scale * shapes.edge_length[s.first + k];
            // From the world-frame values, so that the bound is consistent with the separations
            // the narrow phase computes from them.
            offset_[w] = dot(normal_[w], vertex_[w] - x[i]);
            inradius = std::min(inradius, offset_[w]);
        }
        inradius_[i] = inradius;
    }
}

template <bool ClocksDone>
[[gnu::noinline]] void PolygonShadowPair::refresh_grains(std::size_t begin, std::size_t end) {
    refresh_loop<ClocksDone>(begin, end);
}

#if defined(__x86_64__)
// The same loop compiled for AVX2 (VEX: a block's quads in one instruction each). No FMA, so
// the same blocks bit for bit (AVX2PairLoopIsTheBaselineOneBitForBit runs both).
template <bool ClocksDone>
[[gnu::noinline, gnu::target("avx2")]] void
PolygonShadowPair::refresh_grains_avx2(std::size_t begin, std::size_t end) {
    refresh_loop<ClocksDone>(begin, end);
}
#endif

void PolygonShadowPair::refresh_polygons() {
    const Grains& g = sim_.grains;
    const Shapes& shapes = sim_.shapes;
    const std::size_t n = g.count();
    cos_sin(g.theta, cos_, sin_);
    // The bounds first: the motion clocks' arm takes the largest of this step and the last.
    // They change only with the sizes (fix expand) and the shapes, so they are recomputed only
    // when either differs, bit for bit, from what they were last computed from: two memcmp
    // read 60 kB for 5,000 grains, where the pass read and wrote 140 kB with an indexed load
    // per grain.
    const bool sizes_fixed =
        bounds_valid_ && same_bits(g.size, bounds_size_) && same_bits(g.shape, bounds_shape_);
    if (!sizes_fixed) {
        double r = 0.0;
        for (std::size_t i = 0; i < n; ++i) {
            shape_radius_[i] = shapes[g.shape[i]].bounding_radius;
            bound_[i] = g.size[i] * shape_radius_[i];
            r = std::max(r, bound_[i]);
        }
        bounds_size_ = g.size;
        bounds_shape_ = g.shape;
        bounds_rmax_ = r;
        bounds_valid_ = true;
    }
    const double rmax = bounds_rmax_;
    // The farthest a vertex of a partner can be from an edge of the grain: both within their
    // bounding circles plus alert (pairs beyond are skipped, and lose their certificate).
    const double arm = 4.0 * std::max(rmax, clock_rmax_) + alert_;
    // Without certificates nothing reads the clocks: they stand still.
    const bool clocks = certify_;
    if (clocks) clock_rmax_ = rmax;
#if defined(__x86_64__)
    if (wide_kernel_) {
        // Every grain a full block (the study's hexagons): the clocks in a pass of their own,
        // four grains at a time, then copied into the blocks.
        if (clocks && all_full_blocks_) {
            const ClockArrays clock{clock_.data(), turn_.data(), clock_x_.data(),
                                    clock_theta_.data(), clock_size_.data()};
            // The sizes the clocks last advanced from are this step's when the bounds' are
            // and the clocks advanced at the last refresh (sizes_fixed: the growth term is +0).
            if (sizes_fixed && clock_sizes_current_)
                advance_clocks_avx2<true>(clock, g.x.data(), g.theta.data(), g.size.data(),
                                          bound_.data(), shape_radius_.data(), arm, n);
            else
                advance_clocks_avx2<false>(clock, g.x.data(), g.theta.data(), g.size.data(),
                                           bound_.data(), shape_radius_.data(), arm, n);
            refresh_clocks_done_ = true;
        } else {
            refresh_clocks_done_ = false;
        }
    }
#endif
    refresh_arm_ = arm;
    refresh_clocks_ = clocks;
    // This refresh advances every grain's clock (in the pass above or in refresh_loop), from
    // this step's sizes; standing still, the clocks keep older ones.
    clock_sizes_current_ = clocks;
    refreshed_ = 0;
}

void PolygonShadowPair::refresh_range(std::size_t begin, std::size_t end) {
#if defined(__x86_64__)
    if (wide_kernel_) {
        refresh_clocks_done_ ? refresh_grains_avx2<true>(begin, end)
                             : refresh_grains_avx2<false>(begin, end);
        return;
    }
#endif
    refresh_grains<false>(begin, end);
}

double PolygonShadowPair::match_tolerance(int i) const {
    // The shortest edge of the shape times the size is the shortest of the scaled edges (scaling
    // by a positive factor keeps the order, rounding included).
    const Grains& g = sim_.grains;
    return 0.05 * (g.size[i] * shortest_edge_[g.shape[i]]);
}

inline PolygonView PolygonShadowPair::view(int i) const {
    const int v0 = vertex_first_[i], n = vertex_first_[i + 1] - v0;
    // A padded polygon is its block only (the SAT then evaluates every edge, so it needs no
    // pruning bound): the pair loop stays off the other arrays.
    if (n <= soa_width)
        return PolygonView{nullptr,          nullptr, nullptr, n,
                           sim_.grains.x[i], nullptr, 0.0,     soa_[i].value};
    return PolygonView{&vertex_[v0],     &normal_[v0], &length_[v0], n,
                       sim_.grains.x[i], &offset_[v0], inradius_[i]};
}

template <bool Friction, bool Record, int Points>
[[gnu::always_inline]] inline PolygonShadowPair::PairTally
PolygonShadowPair::pair_points(const PairArrays& a, const ShadowPoint* pts, int count, int i, int j,
                               std::size_t p, double gn, double spring_dt) {
    if constexpr (Points > 0) count = Points;
    int active = 0;
    for (int k = 0; k < count; ++k) active += pts[k].h > 0.0 ? 1 : 0;
    PolygonPairHistory::Record& rec = history_[p];
    if (active == 0) {
        if constexpr (Friction) PolygonPairHistory::clear_springs(rec);
        return {};
    }
    const ContactLaw& law = coeff_.grain;
    ContactLaw point_law = law;
    const Vec2 ci = a.x[i], cj = a.x[j];
    const double rmin = std::min(a.bound[i], a.bound[j]);
    const double deep_h = 0.05 * rmin;
    Vec2 body[PolygonPairHistory::max_springs];
    double xi[PolygonPairHistory::max_springs] = {0.0, 0.0, 0.0, 0.0};
    if constexpr (Friction) {
        point_law.mu = pair_friction(sim_.grains, i, j, law.mu, mu_override_);
        const Vec2 rot{a.cos[i], a.sin[i]};
        for (int k = 0; k < count; ++k) body[k] = to_body(pts[k].x, ci, rot);
        if (!match_in_order(rec, pts, count, xi)) {
            Spring old[PolygonPairHistory::max_springs];
            const int nold = history_.previous(p, old);
            springs_created_ += match_springs(old, nold, pts, count, body,
                                              std::min(match_tolerance(i), match_tolerance(j)), xi);
        }
        PolygonPairHistory::clear_springs(rec);
    }
    // The grains' forces and torques are read once and written once per pair: in registers each
    // point adds its share in the order the points come, so the sums are those of one update
    // per point.
    const Vec2 vi = a.v[i], vj = a.v[j];
    const double wi = a.omega[i], wj = a.omega[j];
    Vec2 fi = a.f[i], fj = a.f[j];
    double ti = a.torque[i], tj = a.torque[j];
    PairTally tally;
    double hmax = 0.0;
    int rank = 0;
    for (int k = 0; k < count; ++k) {
        const ShadowPoint q = pts[k];
        if (!(q.h > 0.0)) continue;
        const Vec2 vrel = (vj + cross(wj, q.x - cj)) - (vi + cross(wi, q.x - ci));
        const ContactForce cf =
            contact_force(point_law, q.h, q.n, vrel, gn, xi[k], spring_dt, Friction);
        if constexpr (Friction) {
            // Up to two points (the common cases) fill the record's inline springs.
            if constexpr (Points > 0 && Points <= PolygonPairHistory::inline_springs)
                PolygonPairHistory::set_inline(rec, rank, q.id, xi[k], body[k]);
            else
                history_.append(p, rec, Spring{q.id, xi[k], body[k]});
        }
        ++rank;
        const Vec2 F = cf.fn * q.n + cf.ft * perp(q.n);
        fi -= F;
        fj += F;
        ti -= cross(q.x - ci, F);
        tj += cross(q.x - cj, F);
        hmax = std::max(hmax, q.h);
        tally.deep += (q.h > deep_h) | q.fallback;
        if constexpr (Record)
            sim_.contacts.points.push_back(ContactPoint{i, j, q.id, q.x, q.n, q.h, cf.fn, cf.ft,
                                                        q.type, static_cast<std::uint8_t>(active),
                                                        cf.sliding});
    }
    if constexpr (Friction && Points > 0 && Points <= PolygonPairHistory::inline_springs)
        history_.end_inline(rec, rank);
    a.f[i] = fi;
    a.f[j] = fj;
    a.torque[i] = ti;
    a.torque[j] = tj;
    // Division by rmin > 0 keeps the order: the largest h gives the largest ratio.
    tally.overlap = hmax / rmin;
    return tally;
}

namespace {
bool any_lane(LaneMask m) {
    return (m[0] | m[1]) != 0;
}
bool any_lane(LaneMask4 m) {
    return (m[0] | m[1] | m[2] | m[3]) != 0;
}

template <bool Friction, class V, class M>
[[gnu::always_inline]] inline EndsLaw<V>
ends_law(V x, V y, V nx, V ny, V h, M penetrates, V cix, V ciy, V cjx, V cjy, V vix, V viy, V vjx,
         V vjy, V wi, V wj, V gn, V mu, V xi, const ContactLaw& law, double spring_dt) {
    EndsLaw<V> o;
    o.rix = x - cix;
    o.riy = y - ciy;
    o.rjx = x - cjx;
    o.rjy = y - cjy;
    // vrel = (vj + wj x rj) - (vi + wi x ri), w x r = (w (-r.y), w r.x). Written a - b for
    // a + (-b) (IEEE's subtraction is that sum), and b (-c) as -(b c) (rounding is symmetric):
    // the same bits as Vec2's, with no sign flip waiting on each term.
    const V vx = (vjx - wj * o.rjy) - (vix - wi * o.riy);
    const V vy = (vjy + wj * o.rjx) - (viy + wi * o.rix);
    // contact_force_from_rates at each end: hdot = -vrel.n, vt = vrel.perp(n); k_n h + g_n hdot
    // as k_n h - g_n (vrel.n), the same bits.
    V fn = law.kn * h - gn * (vx * nx + vy * ny);
    fn = select(fn < 0.0, V{}, fn);
    V ft = V{};
    M sliding = M{};
    if constexpr (Friction) {
        const V vt = vx * -ny + vy * nx;
        xi = xi + vt * spring_dt;
        ft = -law.kt * xi;
        const V cap = mu * fn;
        // (An end that does not penetrate may exceed its cap of 0: it is left out here too, or
        // the branch below would follow which ends penetrate.)
        sliding = (abs(ft) > cap) & penetrates;
        if (any_lane(sliding)) { // rare in a dense packing: predicted
            const V capped = select(ft > 0.0, cap, -cap);
            ft = select(sliding, capped, ft);
            xi = select(sliding, -capped / law.kt, xi);
        }
    }
    o.fn = fn;
    o.ft = ft;
    o.xi = xi;
    o.sliding = sliding;
    // F = fn n + ft perp(n); the torques cross(r, F) = r.x F.y - r.y F.x
    o.Fx = fn * nx + ft * -ny;
    o.Fy = fn * ny + ft * nx;
    o.ti = o.rix * o.Fy - o.riy * o.Fx;
    o.tj = o.rjx * o.Fy - o.rjy * o.Fx;
    return o;
}

/// Pair k's lanes (0: lanes 0-1, 1: lanes 2-3) of a law over two pairs.
template <int K> EndsLaw<Lanes> pair_lanes(const EndsLaw<Lanes4>& w) {
    return {half<K>(w.rix), half<K>(w.riy), half<K>(w.rjx), half<K>(w.rjy),
            half<K>(w.fn),  half<K>(w.ft),  half<K>(w.xi),  half<K>(w.Fx),
            half<K>(w.Fy),  half<K>(w.ti),  half<K>(w.tj),  half<K>(w.sliding)};
}
} // namespace

template <bool Friction>
[[gnu::always_inline]] inline bool
PolygonShadowPair::springs_in_order(const PolygonPairHistory::Record& rec, const ContactEnds& e,
                                    Lanes& xi) {
    xi = Lanes{0.0, 0.0};
    if constexpr (Friction) {
        const LaneMask penetrates = e.h > 0.0;
        const bool lo_in = penetrates[0] != 0, hi_in = penetrates[1] != 0;
        const int count = (lo_in ? 1 : 0) + (hi_in ? 1 : 0);
        // match_in_order's test: the penetrating points carry the inline springs' features, in
        // order (a spring that dies last is fine: the record keeps the first ones). One branch,
        // taken almost never, rather than one per term (count == 2 is random).
        const std::uint32_t first = pick(lo_in, e.id[0], e.id[1]);
        if ((rec.springs > PolygonPairHistory::inline_springs) | (count > rec.springs) |
            (rec.feature[0] != first) | ((count == 2) & (rec.feature[1] != e.id[1])))
            return false;
        // The high end's spring is the second when the low end penetrates, else the first.
        xi = lanes(rec.xi[0], rec.xi[lo_in ? 1 : 0]);
    }
    return true;
}

template <bool Friction, bool Record>
[[gnu::always_inline]] inline void
PolygonShadowPair::write_pair(const PairArrays& a, const PairContext& c, const RegisterPair& q,
                              const EndsLaw<Lanes>& w, LoopTally& tally) {
    const ContactEnds& e = q.ends;
    const PairOwner& gi = q.gi;
    const int i = gi.index, j = q.j;
    PolygonPairHistory::Record& rec = c.records[q.p];
    const LaneMask penetrates = e.h > 0.0;
    const bool lo_in = penetrates[0] != 0, hi_in = penetrates[1] != 0;
    const int count = (lo_in ? 1 : 0) + (hi_in ? 1 : 0);
    // Accumulated end by end, low then high, as one update per point: an end left out adds -0
    // (to a sum that adds) or +0 (to one that subtracts), which changes no bit.
    const Lanes sub_x = keep_or_plus_zero(penetrates, w.Fx),
                sub_y = keep_or_plus_zero(penetrates, w.Fy);
    const Lanes add_x = keep_or_minus_zero(penetrates, w.Fx),
                add_y = keep_or_minus_zero(penetrates, w.Fy);
    const Lanes sub_t = keep_or_plus_zero(penetrates, w.ti),
                add_t = keep_or_minus_zero(penetrates, w.tj);
    PackedVec2 fi = load(a.f[i]);
    fi = (fi - pack(sub_x[0], sub_y[0])) - pack(sub_x[1], sub_y[1]);
    store(a.f[i], fi);
    a.torque[i] = (a.torque[i] - sub_t[0]) - sub_t[1];
    PackedVec2 fj = load(a.f[j]);
    fj = (fj + pack(add_x[0], add_y[0])) + pack(add_x[1], add_y[1]);
    store(a.f[j], fj);
    a.torque[j] = (a.torque[j] + add_t[0]) + add_t[1];
    if constexpr (Friction) {
        // The springs in point order: the low end's first, then the high end's, which takes
        // the first slot when the low end does not penetrate (a slot past the count is unread).
        // Body points: to_body, rotated by the grain's inverse rotation.
        const double cs = gi.cos, sn = -gi.sin;
        const Lanes bx = cs * w.rix + -(sn * w.riy), by = cs * w.riy + sn * w.rix;
        PolygonPairHistory::set_inline(rec, 0, e.id[0], w.xi[0], Vec2{bx[0], by[0]});
        PolygonPairHistory::set_inline(rec, lo_in ? 1 : 0, e.id[1], w.xi[1], Vec2{bx[1], by[1]});
        PolygonPairHistory::set_inline_count(rec, count);
        tally.springs += static_cast<std::size_t>(count);
    }
    // An end that does not penetrate has h <= 0 (or NaN): it raises neither the maximum nor
    // the deep count.
    const double rmin = std::min(gi.bound, c.grains[j].bound);
    const double deep_h = 0.05 * rmin;
    const double hmax = std::max(std::max(0.0, e.h[0]), e.h[1]);
    tally.overlap = std::max(tally.overlap, hmax / rmin);
    tally.deep += (e.h[0] > deep_h ? 1 : 0) + (e.h[1] > deep_h ? 1 : 0);
    ++tally.register_path;
    if constexpr (Record) {
        const ContactType type = count == 2 ? ContactType::edge_edge : ContactType::corner_edge;
        for (int k = 0; k < 2; ++k)
            if (penetrates[k])
                sim_.contacts.points.push_back(ContactPoint{
                    i, j, e.id[k], Vec2{e.x[k], e.y[k]}, Vec2{e.nx[k], e.ny[k]}, e.h[k], w.fn[k],
                    w.ft[k], type, static_cast<std::uint8_t>(count), w.sliding[k] != 0});
    }
}

template <bool Friction, bool Record>
[[gnu::always_inline]] inline void
PolygonShadowPair::certified_pair_points(const PairArrays& a, const PairContext& c,
                                         const RegisterPair& q, Lanes xi, double spring_dt,
                                         LoopTally& tally) {
    const ContactEnds& e = q.ends;
    const PairOwner& gi = q.gi;
    const PairGrain& gj = c.grains[q.j];
    const double mu =
        Friction ? pair_friction(c.grain_mu, gi.index, q.j, c.law.mu, c.mu_override) : 0.0;
    const EndsLaw<Lanes> w = ends_law<Friction>(
        e.x, e.y, e.nx, e.ny, e.h, e.h > 0.0, broadcast(x_of(gi.x)), broadcast(y_of(gi.x)),
        broadcast(gj.x.x), broadcast(gj.x.y), broadcast(x_of(gi.v)), broadcast(y_of(gi.v)),
        broadcast(gj.v.x), broadcast(gj.v.y), broadcast(gi.omega), broadcast(gj.omega),
        broadcast(c.damping[q.p]), broadcast(mu), xi, c.law, spring_dt);
    write_pair<Friction, Record>(a, c, q, w, tally);
}

template <bool Friction, bool Record>
[[gnu::always_inline]] inline void
PolygonShadowPair::certified_pair_points(const PairArrays& a, const PairContext& c,
                                         const RegisterPair& q, Lanes xi_q, const RegisterPair& r,
                                         Lanes xi_r, double spring_dt, LoopTally& tally) {
    const ContactEnds& e = q.ends;
    const ContactEnds& f = r.ends;
    const PairGrain& qj = c.grains[q.j];
    const PairGrain& rj = c.grains[r.j];
    const double mu_q =
        Friction ? pair_friction(c.grain_mu, q.gi.index, q.j, c.law.mu, c.mu_override) : 0.0;
    const double mu_r =
        Friction ? pair_friction(c.grain_mu, r.gi.index, r.j, c.law.mu, c.mu_override) : 0.0;
    const EndsLaw<Lanes4> w = ends_law<Friction>(
        join(e.x, f.x), join(e.y, f.y), join(e.nx, f.nx), join(e.ny, f.ny), join(e.h, f.h),
        join(e.h > 0.0, f.h > 0.0), spread(x_of(q.gi.x), x_of(r.gi.x)),
        spread(y_of(q.gi.x), y_of(r.gi.x)), spread(qj.x.x, rj.x.x), spread(qj.x.y, rj.x.y),
        spread(x_of(q.gi.v), x_of(r.gi.v)), spread(y_of(q.gi.v), y_of(r.gi.v)),
        spread(qj.v.x, rj.v.x), spread(qj.v.y, rj.v.y), spread(q.gi.omega, r.gi.omega),
        spread(qj.omega, rj.omega), spread(c.damping[q.p], c.damping[r.p]), spread(mu_q, mu_r),
        join(xi_q, xi_r), c.law, spring_dt);
    // In list order: the first pair's sums before the second's, as one pair at a time.
    write_pair<Friction, Record>(a, c, q, pair_lanes<0>(w), tally);
    write_pair<Friction, Record>(a, c, r, pair_lanes<1>(w), tally);
}

template <bool Friction, bool Record>
[[gnu::noinline]] PolygonShadowPair::PairTally
PolygonShadowPair::deep_pair_points(PairArrays a, const ShadowPoint* pts, int count, int i, int j,
                                    std::size_t p, double gn, double spring_dt) {
    return pair_points<Friction, Record, 0>(a, pts, count, i, j, p, gn, spring_dt);
}

template <bool Friction>
[[gnu::always_inline]] inline PolygonShadowPair::PairFront
PolygonShadowPair::pair_front(const PairArrays& a, const PairContext& c, int p, RegisterPair& q) {
    // Grain i's padded block, which is all the register path reads of it (none for a polygon of
    // more than soa_width vertices: general_pair then sees its view). Read per pair, not per
    // row: a loop over rows would end each row on a branch as random as the row's length.
    const int i = c.row[p];
    const PairGrain& own = c.grains[i];
    const int ni = own.vertices;
    const double* const bi = ni <= soa_width ? c.soa[i].value : nullptr;
    q.gi = PairOwner{load(own.x), load(own.v), own.omega, a.cos[i], a.sin[i], own.bound, i};
    // (j's block and record were written by this chunk's refresh, just before: in cache, and a
    // prefetch of them, needed while the blocks were written all before the loop, saves
    // nothing now.)
    const int j = c.partner[p];
    q.j = j;
    q.p = p;
    const std::size_t slot = static_cast<std::size_t>(p);
    const double reach = q.gi.bound + c.grains[j].bound + c.alert;
    const PackedVec2 d = load(c.grains[j].x) - q.gi.x;
    if (dot(d, d) >= reach * reach) {
        // The motion clocks bound separations of pairs within reach only.
        c.certificates[slot].drop();
        // A pair that returns without writing springs loses last step's (in place).
        if constexpr (Friction) PolygonPairHistory::clear_springs(c.records[slot]);
        return PairFront::done;
    }
    const int nj = c.grains[j].vertices;
    if (c.certify && bi != nullptr && nj <= soa_width) {
        const double* const bj = c.soa[j].value;
        PolygonPairHistory::Record& rec = c.records[slot];
        if (still_separated(bi, ni, bj, nj, rec.shadow, c.alert)) {
            // No point: the pair's springs die, as general_pair's would.
            if constexpr (Friction) PolygonPairHistory::clear_springs(rec);
            return PairFront::done;
        }
        // A pair certified through (nearly every contacting pair of a dense packing): its
        // points in registers, with no search.
        const auto keep = [&](const ContactEnds& ends) __attribute__((always_inline)) {
            q.ends = ends;
            return true;
        };
        if (certified_contact(bi, ni, bj, nj, rec.shadow, c.certificates[slot], c.alert, c.mode,
                              keep))
            return PairFront::ends;
    }
    return PairFront::general;
}

template <bool Friction, bool Record>
[[gnu::always_inline]] inline void
PolygonShadowPair::pair_general(const PairArrays& a, const RegisterPair& q, double spring_dt,
                                ShadowPoint* pts, LoopTally& row) {
    // The general path, which finds state and record untouched.
    const PairTally t = general_pair<Friction, Record>(
        a, q.gi.index, q.j, static_cast<std::size_t>(q.p), spring_dt, pts);
    row.overlap = std::max(row.overlap, t.overlap);
    row.deep += t.deep;
    row.switches += t.switched ? 1 : 0;
}

template <bool Friction, bool Record>
[[gnu::always_inline]] inline void
PolygonShadowPair::pair_alone(const PairArrays& a, const PairContext& c, PairFront front,
                              const RegisterPair& q, double spring_dt, ShadowPoint* pts,
                              LoopTally& row) {
    if (front == PairFront::done) return;
    Lanes xi;
    if (front == PairFront::ends && springs_in_order<Friction>(c.records[q.p], q.ends, xi))
        certified_pair_points<Friction, Record>(a, c, q, xi, spring_dt, row);
    else // not certified through, or its springs need matching
        pair_general<Friction, Record>(a, q, spring_dt, pts, row);
}

template <bool Friction, bool Record>
[[gnu::always_inline]] inline PolygonShadowPair::LoopTally
PolygonShadowPair::all_pairs(const PairArrays& arrays, const PairContext& context, double spring_dt,
                             ShadowPoint* pts) {
    // Copied into locals once for all the pairs (see PairContext): then in registers, or in stack
    // slots the pair kernel reloads, instead of reloaded from the style after every store.
    const PairContext c = context;
    const PairArrays a = arrays;
    LoopTally tally;
    // Pair by pair in list order (rows in order, each row's pairs in order): the sums on every
    // grain are those of the loop over rows. In chunks of refresh_chunk pairs: before a chunk
    // the refresh writes the blocks of the grains it reads (refresh_need_), so that they are
    // still in cache when read (written all before the loop, the pair loop's other streams
    // evicted each block from L2 just before its pairs came); during a chunk the next one's
    // block lines are asked for, to be written (without, the refresh waits on each from L3).
    std::size_t refreshed = refreshed_;
    for (int p0 = 0; p0 < c.pair_count; p0 += refresh_chunk) {
        const std::size_t need = static_cast<std::size_t>(c.refresh_need[p0 / refresh_chunk]);
        if (need > refreshed) {
            refresh_range(refreshed, need);
            refreshed = need;
        }
        const int p1 = std::min(c.pair_count, p0 + refresh_chunk);
        // The next chunk's blocks asked for, to be written: half a block and half a PairGrain
        // line per pair.
        const std::size_t next = p1 < c.pair_count
                                     ? static_cast<std::size_t>(c.refresh_need[p1 / refresh_chunk])
                                     : refreshed;
        const char* line = reinterpret_cast<const char*>(c.soa + refreshed);
        const char* const line_end =
            reinterpret_cast<const char*>(c.soa + std::max(next, refreshed));
        const char* pg = reinterpret_cast<const char*>(c.grains + refreshed);
        const auto ask = [&]() __attribute__((always_inline)) {
            if (line < line_end) {
                __builtin_prefetch(line, 1);
                __builtin_prefetch(line + 64, 1);
                __builtin_prefetch(pg, 1);
                line += 128;
                pg += 32;
            }
        };
        // Two pairs at a time when both are certified through: their fronts one after the
        // other, then their laws in the four lanes of one vector, so that the two laws' chains
        // of dependences run side by side. The pairs between them that write nothing (beyond
        // reach, still separated) do not part them; any other pair goes alone, in list order,
        // so that every grain's sums are those of one pair at a time.
        int p = p0;
        while (p < p1) {
            ask();
            RegisterPair q;
            const PairFront fq = pair_front<Friction>(a, c, p++, q);
            Lanes xi_q;
            if (fq != PairFront::ends ||
                !springs_in_order<Friction>(c.records[q.p], q.ends, xi_q)) {
                pair_alone<Friction, Record>(a, c, fq, q, spring_dt, pts, tally);
                continue;
            }
            bool written = false;
            while (p < p1) {
                ask();
                RegisterPair r;
                const PairFront fr = pair_front<Friction>(a, c, p++, r);
                if (fr == PairFront::done) continue;
                Lanes xi_r;
                if (fr == PairFront::ends &&
                    springs_in_order<Friction>(c.records[r.p], r.ends, xi_r)) {
                    certified_pair_points<Friction, Record>(a, c, q, xi_q, r, xi_r, spring_dt,
                                                            tally);
                } else {
                    certified_pair_points<Friction, Record>(a, c, q, xi_q, spring_dt, tally);
                    pair_general<Friction, Record>(a, r, spring_dt, pts, tally);
                }
                written = true;
                break;
            }
            if (!written) certified_pair_points<Friction, Record>(a, c, q, xi_q, spring_dt, tally);
        }
    }
    refreshed_ = refreshed;
    // A copy: `tally` itself stays a local (in registers) instead of being the return slot,
    // which is memory the compiler would update at every pair.
    const LoopTally out = tally;
    return out;
}

template <bool Friction, bool Record>
[[gnu::noinline]] PolygonShadowPair::LoopTally
PolygonShadowPair::rows(const PairArrays& arrays, const PairContext& context, double spring_dt,
                        ShadowPoint* pts) {
    return all_pairs<Friction, Record>(arrays, context, spring_dt, pts);
}

#if defined(__x86_64__)
// The same loop compiled for AVX2 (VEX encoding: three-operand instructions, so fewer register
// copies in a kernel short of registers). No FMA: every operation stays the separate IEEE
// multiply and add the baseline build does, so the forces are the same bit for bit
// (tests/pair/test_polygon_certificate.cpp compares the two).
template <bool Friction, bool Record>
[[gnu::noinline, gnu::target("avx2")]] PolygonShadowPair::LoopTally
PolygonShadowPair::rows_avx2(const PairArrays& arrays, const PairContext& context, double spring_dt,
                             ShadowPoint* pts) {
    return all_pairs<Friction, Record>(arrays, context, spring_dt, pts);
}
#endif

template <bool Friction, bool Record>
[[gnu::noinline]] PolygonShadowPair::PairTally
PolygonShadowPair::general_pair(const PairArrays& a, int i, int j, std::size_t slot,
                                double spring_dt, ShadowPoint* pts) {
    const PolygonView pi = view(i);
    ShadowState& st = history_[slot].shadow;
    const PolygonView pj = view(j);
    const int ref_body = st.ref_body, ref_edge = st.ref_edge;
    const int count = collide(pi, pj, st, alert_, mode_, pts, hysteresis_,
                              certify_ ? &certificates_[slot] : nullptr);
    if (count == 0) {
        if constexpr (Friction) PolygonPairHistory::clear_springs(history_[slot]);
        return {};
    }
    // The point count is 1 or 2 about at random: one switch on it, then loops of a compile-time
    // length, instead of a mispredicted exit in each loop over the points. More than 2 is a deep
    // fallback: rare, out of line so that the common cases stay small enough for the compiler to
    // inline what they call.
    const double gn = pair_damping_[slot];
    PairTally t;
    switch (count) {
    case 1:
        t = pair_points<Friction, Record, 1>(a, pts, 1, i, j, slot, gn, spring_dt);
        break;
    case 2:
        t = pair_points<Friction, Record, 2>(a, pts, 2, i, j, slot, gn, spring_dt);
        break;
    default:
        t = deep_pair_points<Friction, Record>(a, pts, count, i, j, slot, gn, spring_dt);
        break;
    }
    t.switched = ref_body >= 0 && (st.ref_body != ref_body || st.ref_edge != ref_edge);
    return t;
}

template <bool Friction, bool Record> void PolygonShadowPair::compute_grains(double spring_dt) {
    Grains& g = sim_.grains;
    const int n = static_cast<int>(g.count());
    const PairArrays a{g.x.data(),      g.v.data(),    g.omega.data(), g.f.data(),
                       g.torque.data(), bound_.data(), cos_.data(),    sin_.data()};
    ShadowPoint pts[4]; // general_pair's (once: its default values cost a memset)
    const NeighborList& nl = sim_.neighbors;
    if (pair_row_builds_ != nl.builds || pair_row_.size() != nl.pair_count()) {
        pair_row_.resize(nl.pair_count());
        for (int i = 0; i < n; ++i)
            std::fill(pair_row_.begin() + nl.first[i], pair_row_.begin() + nl.first[i + 1], i);
        pair_row_builds_ = nl.builds;
        const std::size_t chunks = (nl.pair_count() + refresh_chunk - 1) / refresh_chunk;
        refresh_need_.assign(chunks + 1, 0);
        int need = 0;
        for (std::size_t p = 0; p < nl.pair_count(); ++p) {
            need = std::max(need, 1 + std::max(pair_row_[p], nl.partner[p]));
            int& chunk_need = refresh_need_[p / refresh_chunk];
            chunk_need = std::max(chunk_need, need);
        }
    }
    const PairContext context{history_.data(),
                              certificates_.data(),
                              pair_damping_.data(),
                              soa_.data(),
                              pair_grain_.data(),
                              pair_row_.data(),
                              nl.partner.data(),
                              static_cast<int>(nl.pair_count()),
                              refresh_need_.data(),
                              coeff_.grain,
                              g.mu.data(),
                              mu_override_,
                              certify_,
                              mode_,
                              alert_};
    if (!chunked_refresh_) { // every block before the first pair (the check of the chunks)
        refresh_range(0, static_cast<std::size_t>(n));
        refreshed_ = static_cast<std::size_t>(n);
    }
#if defined(__x86_64__)
    const LoopTally t = wide_kernel_ ? rows_avx2<Friction, Record>(a, context, spring_dt, pts)
                                     : rows<Friction, Record>(a, context, spring_dt, pts);
#else
    const LoopTally t = rows<Friction, Record>(a, context, spring_dt, pts);
#endif
    refresh_range(refreshed_, static_cast<std::size_t>(n)); // the grains no pair reads
    refreshed_ = static_cast<std::size_t>(n);
    max_overlap_ = std::max(max_overlap_, t.overlap);
    deep_contacts_ += t.deep;
    reference_switches_ += t.switches;
    history_.add_written(t.springs);
    register_path_pairs_ = t.register_path;
}

template <bool Friction, bool Record> void PolygonShadowPair::compute_walls(double spring_dt) {
    Grains& g = sim_.grains;
    Box& box = sim_.box;
    const ContactLaw& law = coeff_.wall;
    const double damp = 2.0 * law.zeta * std::sqrt(law.kn);
    auto& table = sim_.contacts.points;
    double max_overlap = max_overlap_;
    ContactLaw point_law = law;
    ShadowPoint pts[4];

    for (int side = 0; side < 4; ++side) {
        Wall& wall = box.wall[side];
        if (!wall.exists) continue;
        const Vec2 inward = Box::normal(side);
        const Vec2 wall_point = side < 2 ? Vec2{wall.position, 0.0} : Vec2{0.0, wall.position};
        const double sign = (side == xlo || side == ylo) ? 1.0 : -1.0;
        const Vec2 wall_velocity = side < 2 ? Vec2{wall.velocity, 0.0} : Vec2{0.0, wall.velocity};
        for (int i : wall_candidates_[side]) {
            const double coord = side < 2 ? g.x[i].x : g.x[i].y;
            if (sign * (coord - wall.position) >= bound_[i] + alert_) continue;
            const PolygonView pi = view(i);
            const int count = collide_wall(pi, wall_point, inward, alert_, pts);
            int active = 0;
            for (int k = 0; k < count; ++k) active += pts[k].h > 0.0 ? 1 : 0;
            if (active == 0) continue;
            const std::size_t slot = 4 * static_cast<std::size_t>(i) + side;
            const double gn = damp * std::sqrt(g.mass[i]); // a wall has infinite mass
            if constexpr (Friction)
                point_law.mu = mu_override_ && g.mu[i] >= 0 ? std::min(g.mu[i], law.mu) : law.mu;
            for (int k = 0; k < count; ++k) {
                const ShadowPoint& q = pts[k];
                if (!(q.h > 0.0)) continue;
                double xi = 0.0;
                if constexpr (Friction) {
                    bool found = false;
                    for (const Spring& s : wall_history_.previous(slot))
                        if (s.feature == q.id) {
                            xi = s.xi;
                            found = true;
                            break;
                        }
                    if (!found) ++springs_created_;
                }
                const Vec2 vrel = wall_velocity - (g.v[i] + cross(g.omega[i], q.x - g.x[i]));
                const ContactForce cf =
                    contact_force(point_law, q.h, q.n, vrel, gn, xi, spring_dt, Friction);
                if constexpr (Friction) wall_history_.store(slot, Spring{q.id, xi, {}});
                const Vec2 F = cf.fn * q.n + cf.ft * perp(q.n);
                g.f[i] -= F;
                g.torque[i] -= cross(q.x - g.x[i], F);
                wall.force += cf.fn;
                wall.shear += cf.ft;
                wall.stiffness_sum += law.kn;
                wall.damping_sum += gn;
                ++wall.contacts;
                max_overlap = std::max(max_overlap, q.h / bound_[i]);
                if (q.h > 0.05 * bound_[i]) ++deep_contacts_;
                if constexpr (Record)
                    table.push_back(ContactPoint{i, -1 - side, q.id, q.x, q.n, q.h, cf.fn, cf.ft,
                                                 q.type, static_cast<std::uint8_t>(active),
                                                 cf.sliding});
            }
        }
    }
    max_overlap_ = max_overlap;
}

void PolygonShadowPair::compute() {
    const NeighborList& nl = sim_.neighbors;
    const std::size_t n = sim_.grains.count();
    if (vertex_first_.size() != n + 1) size_buffers(); // grains added or removed mid-run
    refresh_polygons();
    wall_candidates_.update(sim_.grains, sim_.box, nl, bound_, alert_);
    // The run's setup recomputes the forces of a step already integrated: the springs keep their
    // elongation (LAMMPS's shearupdate = 0 in setup), so that splitting a run changes nothing.
    const bool setup = setup_pending_ && sim_.step == init_step_;
    setup_pending_ = false;
    const double spring_dt = setup ? 0.0 : sim_.dt;
    const bool grain_friction = coeff_.grain.frictional() || mu_override_;
    const bool wall_friction = coeff_.wall.frictional() || mu_override_;

    if (restore_pending_) restore_saved_state();
    const std::size_t pairs = nl.pair_count();
    if (nl.builds != builds_seen_) {
        // Carry each pair's reference edge (hysteresis) and springs into the new list.
        history_.remap(nl.previous_index);
        builds_seen_ = nl.builds;
        certificates_.clear(); // renewed by each pair's next full search
    }
    history_.resize(pairs);
    if (certificates_.size() != pairs) certificates_.assign(pairs, ShadowCertificate{});
    update_pair_damping();
    if (grain_friction)
        history_.begin_step();
    else if (history_.size() > 0)
        history_.drop_springs();
    if (wall_friction)
        wall_history_.begin_step(4 * n);
    else
        wall_history_.clear();

    const bool record = sim_.contacts.record;
    if (record) {
        sim_.contacts.points.clear();
        sim_.contacts.step = sim_.step;
    }
    max_overlap_ = 0.0;
    const long long deep_before = deep_contacts_;
    // One dispatch per step to the kernels the scene needs.
    auto run = [&]<bool F, bool R>(bool walls) {
        walls ? compute_walls<F, R>(spring_dt) : compute_grains<F, R>(spring_dt);
    };
    auto kernel = [&](bool friction, bool walls) {
        if (friction)
            record ? run.operator()<true, true>(walls) : run.operator()<true, false>(walls);
        else
            record ? run.operator()<false, true>(walls) : run.operator()<false, false>(walls);
    };
    kernel(grain_friction, false);
    kernel(wall_friction, true);
    if (deep_contacts_ > deep_before && !deep_warned_) {
        deep_warned_ = true;
        sim_.out.warning(fmt::format("pair polygon/shadow: step {}: an overlap deeper than 5% of "
                                     "a grain's radius (largest {:.3g}); the stiffness may be too "
                                     "low for the load",
                                     sim_.step, max_overlap_));
    }
}

void PolygonShadowPair::update_pair_damping() {
    const Grains& g = sim_.grains;
    const NeighborList& nl = sim_.neighbors;
    const ContactLaw& law = coeff_.grain;
    const double damp = 2.0 * law.zeta * std::sqrt(law.kn);
    // Masses change only under fix expand or set: most steps compare 8 bytes per grain instead
    // of a division and a square root per pair.
    const bool same =
        damping_builds_ == nl.builds && damping_law_ == damp &&
        pair_damping_.size() == nl.pair_count() && damping_mass_.size() == g.mass.size() &&
        std::memcmp(damping_mass_.data(), g.mass.data(), g.mass.size() * sizeof(double)) == 0;
    if (same) return;
    pair_damping_.resize(nl.pair_count());
    const int n = static_cast<int>(g.count());
    for (int i = 0; i < n; ++i)
        for (int p = nl.first[i]; p < nl.first[i + 1]; ++p) {
            const int j = nl.partner[p];
            const double meff = g.mass[i] * g.mass[j] / (g.mass[i] + g.mass[j]);
            pair_damping_[static_cast<std::size_t>(p)] = damp * std::sqrt(meff);
        }
    damping_mass_ = g.mass;
    damping_law_ = damp;
    damping_builds_ = nl.builds;
}

void PolygonShadowPair::write_state(BinaryWriter& w) const {
    const Grains& g = sim_.grains;
    const NeighborList& nl = sim_.neighbors;
    w.value(state_magic);
    if (restore_pending_) {
        // Read but not applied yet (no compute since read_state): pass it through unchanged.
        std::uint64_t grain_springs = 0;
        for (const SavedSpring& s : saved_springs_) grain_springs += s.tag_j >= 0 ? 1 : 0;
        w.value(grain_springs);
        for (const SavedSpring& s : saved_springs_)
            if (s.tag_j >= 0) write_spring(w, s.tag_i, s.tag_j, s.spring);
        w.value(static_cast<std::uint64_t>(saved_springs_.size()) - grain_springs);
        for (const SavedSpring& s : saved_springs_)
            if (s.tag_j < 0) write_spring(w, s.tag_i, s.tag_j, s.spring);
        w.value(static_cast<std::uint64_t>(saved_states_.size()));
        for (const SavedState& s : saved_states_) write_shadow_state(w, s.tag_i, s.tag_j, s.state);
        return;
    }
    // Slots are those of the list of the last compute; tags make the saved state independent of
    // the list the restarted run builds.
    const int n = static_cast<int>(g.count());
    const bool list_matches = builds_seen_ == nl.builds && vertex_first_.size() == g.count() + 1;
    const bool springs_ok = list_matches && history_.pairs() == nl.pair_count();
    w.value(static_cast<std::uint64_t>(springs_ok ? history_.size() : 0));
    if (springs_ok && history_.size() > 0)
        for (int i = 0; i < n; ++i)
            for (int p = nl.first[i]; p < nl.first[i + 1]; ++p) {
                Spring springs[PolygonPairHistory::max_springs];
                const int count = history_.current(static_cast<std::size_t>(p), springs);
                for (int k = 0; k < count; ++k)
                    write_spring(w, g.tag[i], g.tag[nl.partner[p]], springs[k]);
            }
    const auto& wbegin = wall_history_.current_begin();
    const auto& wcount = wall_history_.current_count();
    const auto& wcur = wall_history_.current();
    const bool walls_ok = wbegin.size() == 4 * g.count();
    w.value(static_cast<std::uint64_t>(walls_ok ? wcur.size() : 0));
    if (walls_ok)
        for (std::size_t slot = 0; slot < wbegin.size(); ++slot)
            for (std::uint32_t k = wbegin[slot]; k < wbegin[slot] + wcount[slot]; ++k)
                write_spring(w, g.tag[slot / 4], -1 - static_cast<int>(slot % 4), wcur[k]);
    const bool states_ok = list_matches && history_.pairs() == nl.pair_count();
    std::uint64_t states = 0;
    if (states_ok)
        for (std::size_t p = 0; p < history_.pairs(); ++p) {
            const ShadowState& s = history_[p].shadow;
            states += (s.ref_body >= 0 || s.sep_body >= 0) ? 1 : 0;
        }
    w.value(states);
    if (states > 0)
        for (int i = 0; i < n; ++i)
            for (int p = nl.first[i]; p < nl.first[i + 1]; ++p) {
                const ShadowState& s = history_[static_cast<std::size_t>(p)].shadow;
                if (s.ref_body >= 0 || s.sep_body >= 0)
                    write_shadow_state(w, g.tag[i], g.tag[nl.partner[p]], s);
            }
}

void PolygonShadowPair::read_state(BinaryReader& r) {
    if (r.value<std::uint32_t>() != state_magic)
        throw InputError("restart data: not the state of pair_style polygon/shadow");
    saved_springs_.clear();
    saved_states_.clear();
    for (int part = 0; part < 2; ++part) {
        const auto count = r.count(2 * 4, "polygon/shadow springs");
        for (std::uint64_t k = 0; k < count; ++k) {
            SavedSpring s;
            r.value(s.tag_i);
            r.value(s.tag_j);
            r.value(s.spring.feature);
            r.value(s.spring.xi);
            r.value(s.spring.body_point.x);
            r.value(s.spring.body_point.y);
            if ((part == 0) != (s.tag_j >= 0))
                throw InputError("restart data of pair_style polygon/shadow is corrupt");
            saved_springs_.push_back(s);
        }
    }
    const auto states = r.count(2 * 4, "polygon/shadow contact states");
    for (std::uint64_t k = 0; k < states; ++k) {
        SavedState s;
        r.value(s.tag_i);
        r.value(s.tag_j);
        r.value(s.state.sep_body);
        r.value(s.state.ref_body);
        r.value(s.state.sep_edge);
        r.value(s.state.ref_edge);
        saved_states_.push_back(s);
    }
    history_.clear();
    wall_history_.clear();
    certificates_.clear();
    restore_pending_ = true;
}

void PolygonShadowPair::restore_saved_state() {
    const Grains& g = sim_.grains;
    const NeighborList& nl = sim_.neighbors;
    const std::size_t n = g.count(), pairs = nl.pair_count();
    int max_tag = 0;
    for (int t : g.tag) max_tag = std::max(max_tag, t);
    std::vector<int> row(static_cast<std::size_t>(max_tag) + 1, -1);
    for (std::size_t i = 0; i < n; ++i)
        if (g.tag[i] >= 0) row[g.tag[i]] = static_cast<int>(i);
    auto row_of = [&](int tag) { return tag >= 0 && tag <= max_tag ? row[tag] : -1; };
    auto slot_of = [&](int i, int j) -> long long {
        const auto lo = nl.partner.begin() + nl.first[i], hi = nl.partner.begin() + nl.first[i + 1];
        const auto it = std::lower_bound(lo, hi, j);
        return it != hi && *it == j ? it - nl.partner.begin() : -1;
    };
    // A pair whose rows are now in the other order: the normal (i -> j) and t flip, the feature
    // pair is read the other way, and the body point moves to the new i's frame.
    auto swap_spring = [&](Spring s, int old_i, int old_j) {
        const Vec2 x =
            g.x[old_i] + rotate(s.body_point, std::cos(g.theta[old_i]), std::sin(g.theta[old_i]));
        s.feature = swapped_feature_pair(s.feature);
        s.xi = -s.xi;
        s.body_point = rotate(x - g.x[old_j], std::cos(g.theta[old_j]), -std::sin(g.theta[old_j]));
        return s;
    };

    std::vector<std::pair<std::size_t, Spring>> grain, wall;
    for (const SavedSpring& saved : saved_springs_) {
        int i = row_of(saved.tag_i);
        if (i < 0) continue;
        if (saved.tag_j < 0) {
            wall.emplace_back(4 * static_cast<std::size_t>(i) + (-1 - saved.tag_j), saved.spring);
            continue;
        }
        int j = row_of(saved.tag_j);
        if (j < 0 || i == j) continue;
        Spring s = saved.spring;
        if (i > j) {
            s = swap_spring(s, i, j);
            std::swap(i, j);
        }
        const long long slot = slot_of(i, j);
        if (slot >= 0) grain.emplace_back(static_cast<std::size_t>(slot), s);
    }
    auto by_slot = [](std::vector<std::pair<std::size_t, Spring>>& list) {
        std::stable_sort(list.begin(), list.end(),
                         [](const auto& a, const auto& b) { return a.first < b.first; });
    };
    by_slot(grain);
    by_slot(wall);
    history_.clear();
    history_.resize(pairs);
    for (const auto& [slot, s] : grain)
        if (slot < pairs && history_[slot].springs < PolygonPairHistory::max_springs)
            history_.append(slot, history_[slot], s);
    std::vector<Spring> springs;
    std::vector<std::uint32_t> begin(4 * n, 0), count(4 * n, 0);
    for (const auto& [slot, s] : wall) {
        if (slot >= 4 * n) continue;
        if (count[slot] == 0) begin[slot] = static_cast<std::uint32_t>(springs.size());
        springs.push_back(s);
        ++count[slot];
    }
    wall_history_.set_current(std::move(springs), std::move(begin), std::move(count));

    for (const SavedState& saved : saved_states_) {
        int i = row_of(saved.tag_i), j = row_of(saved.tag_j);
        if (i < 0 || j < 0 || i == j) continue;
        ShadowState s = saved.state;
        if (i > j) {
            std::swap(i, j);
            if (s.sep_body >= 0) s.sep_body = static_cast<std::int8_t>(1 - s.sep_body);
            if (s.ref_body >= 0) s.ref_body = static_cast<std::int8_t>(1 - s.ref_body);
        }
        const long long slot = slot_of(i, j);
        if (slot >= 0) history_[static_cast<std::size_t>(slot)].shadow = s;
    }
    builds_seen_ = nl.builds;
    restore_pending_ = false;
    saved_springs_.clear();
    saved_states_.clear();
}

} // namespace granula

GRANULA_PAIR("polygon/shadow", granula::PolygonShadowPair);
