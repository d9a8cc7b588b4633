#pragma once
// pair_style polygon/shadow: convex polygons with J.J. Moreau's shadow-overlap contacts, adapted
// to soft (MD) contacts (doc/model/polygon-contact.md; the study's polygon family,
// doc/model/shapes.md).
//
// Physics. For each neighbour pair the narrow phase (src/geometry/ShadowOverlap) takes the global
// minimum of the shadow overlap over the edge normals of both polygons (a separating-axis search),
// clips the incident edge against the reference edge and returns the ends of the common segment:
// one point (corner-edge, CE) or two (edge-edge, EE). Each point with overlap h > 0 carries the
// law of doc/model/contact-law.md on its own:
//   f_n = max(0, k_n h + g_n dh/dt),  g_n = 2 zeta sqrt(m_eff k_n),  m_eff = m_i m_j/(m_i + m_j)
//   xi += v_t dt,  f_t = -k_t xi,  |f_t| <= mu f_n   (incremental spring, Coulomb cap)
// so an EE contact has two springs and two dashpots (its damping ratio is sqrt(2) that of CE).
// The normal points from i to j (rows, i < j) whatever polygon is the reference, so a reference
// switch never flips a spring. Springs are keyed by the canonical feature pair (vertex or edge of
// i, vertex or edge of j); a point whose id changed (edges sliding past each other, exactly
// aligned corners) takes the nearest unclaimed old spring of its pair within 5% of the shorter
// edge, by body-frame position in i.
// Storage: one 64-byte record per neighbour pair (styles/pair/polygon_pair_history.h) holds the
// narrow phase's state and the pair's first two springs, rewritten in place each step (a third
// or fourth spring, from a deep fallback, in an overflow list); records follow their pairs
// through rebuilds, and the restart data keys springs by grain tags as before. Grain-wall springs
// are kept by slot (4 x grain + side) in a ContactHistory. The damping coefficient of each pair
// is cached until the list, a mass or the law changes.
// normal edge (default, Mode B'): each end is a vertex against an edge, its depth and force are
//   measured along that edge's normal: the force is -grad(k_n h^2/2), energy is conserved.
// normal common (Mode A, LMGC90): both ends use the reference edge's normal.
// Walls are infinite-mass lines: every vertex behind a wall is a point (a flat face gives two).
//
// Syntax:  pair_style polygon/shadow
//          pair_coeff * * kn K [kt K | ktkn R] [mu M] [damping Z] [normal edge|common]
//                     [alert D] [hysteresis H]
//          pair_coeff * wall kn K ...
// Units: kn, kt in N/m (per unit thickness); alert and hysteresis in m.
//
// Broad phase: the shared Verlet list over bounding circles centred on the centroids; rotation
// never moves such a circle, so the list's displacement criterion is exact for rotating polygons.
// Narrow phase: each grain of <= 6 vertices carries a motion clock (advance_clock: how far any
// of its separations can have moved since the run began), so that a pair's search can reuse its
// certificate (ShadowCertificate) and evaluate two edges instead of twelve, with the same
// answer; a pair that leaves reach drops its certificate (the clock's bound assumes reach).
// Refresh: cos and sin of every angle (libmvec's widest variant), the bounds (only when a size
// or a shape changed: two memcmp otherwise), and the motion clocks (advance_clock; four grains
// per AVX2 instruction when every grain is a hexagon, without the growth term while no size
// changes), in passes of their own; then each grain's padded block and PairGrain record, written
// chunk by chunk inside the pair loop just before the first pairs that read them (refresh_chunk),
// and for the grains no pair reads after it. A hexagon's block comes from its shape's body-frame
// block (ShapeBlock), four doubles per AVX2 instruction, the same operations as the scalar
// rotation.
// Pair loop: one pass over the neighbour pairs in list order (rows; rows_avx2, the same loop
// compiled for AVX2, when the CPU has it); a pair still separated along its cached axis costs
// one edge; a pair certified through takes the register path (CertifiedShadow.h: both ends in
// the two lanes of one vector, with no branch on which of them penetrates, and no search), and
// waits for the next such pair, past the pairs that write nothing, so that the two pairs' laws
// run in the four lanes of one vector (ends_law): their chains of dependences side by side, the
// sums written pair by pair in list order; the others take the general path (general_pair:
// collide() and pair_points), out of line. The same forces bit for bit either way.
#include "api/Style.h"
#include "contact/ContactHistory.h"
#include "contact/PairCoefficients.h"
#include "core/Lanes.h"
#include "core/PackedVec2.h"
#include "geometry/CertifiedShadow.h"
#include "geometry/ShadowOverlap.h"
#include "neighbor/WallCandidates.h"
#include "styles/pair/polygon_pair_history.h"

#include <vector>

namespace granula {

/// The law at the ends of one pair certified through (V = Lanes) or of two (V = Lanes4, a pair
/// per two lanes), lane by lane: pair_points's arithmetic on the same doubles, so the same
/// forces bit for bit whatever the width (pair_style polygon/shadow's register path).
template <class V> struct EndsLaw {
    V rix, riy, rjx, rjy; ///< lever arms from i's and j's centres
    V fn, ft, xi;         ///< forces along n and perp(n), the springs after the step
    V Fx, Fy, ti, tj;     ///< the force on j; the torques of F about i's and j's centres
    decltype(V{} > V{}) sliding;
};

/// The body-frame edges of a shape of soa_width vertices (hexagons), laid out as the first
/// 5 soa_width doubles of a grain's padded block, so that the refresh writes a block with loops
/// of fixed length over flat arrays (four doubles per AVX2 instruction): at flat index m of the
/// rotated part (vertices' x, vertices' y, normals' x, normals' y), the world-frame value is
/// c a[m] + s b[m] (then times the size, plus the centre, for the vertices): for a vertex's x,
/// a = x, b = -y; for its y, a = y, b = x (the same products and sums as rotate()'s).
struct ShapeBlock {
    alignas(32) double a[4 * soa_width] = {};
    alignas(32) double b[4 * soa_width] = {};
    alignas(32) double length[soa_width] = {};
};

class PolygonShadowPair : public Pair {
public:
    PolygonShadowPair(Simulation& sim, const Args& args);
    void coeff(const Args& args) override;
    void init() override;
    void compute() override;
    double normal_stiffness() const override { return coeff_.grain.kn; }
    void reset_history() override;
    double max_relative_overlap() const override { return max_overlap_; }
    void write_state(BinaryWriter& w) const override;
    void read_state(BinaryReader& r) override;

    const PairCoefficients& coefficients() const { return coeff_; }
    NormalMode normal_mode() const { return mode_; }
    /// Tangential springs written by the last compute (grain-grain + grain-wall points).
    std::size_t spring_count() const { return history_.size() + wall_history_.size(); }
    // Counters since the pair style was created (diagnostics and tests).
    long long springs_created() const { return springs_created_; } ///< points that began at xi = 0
    long long reference_switches() const { return reference_switches_; }
    /// Neighbour pairs whose next narrow phase runs on a certificate (two edges evaluated
    /// instead of all, ShadowCertificate).
    std::size_t certified_pairs() const;
    /// Of those, the pairs whose next search evaluates no edge at all (the reference edge
    /// certified too, ShadowCertificate::reference).
    std::size_t reference_certified_pairs() const;
    /// Off: the full search at every step (no motion clocks). The answers are the same bit for
    /// bit either way; this exists to check that they are.
    void use_certificates(bool on) { certify_ = on; }
    /// Off: the pair loop's baseline (SSE2) build even on a CPU with AVX2. The same forces bit
    /// for bit either way; this exists to check that they are.
    void use_wide_kernel(bool on) { wide_kernel_ = on && wide_kernel_available(); }
    /// Off: the refresh writes every grain's block before the pair loop, instead of chunk by
    /// chunk just ahead of the pairs that read them (refresh_chunk). The same forces bit for bit
    /// either way; this exists to check that they are.
    void use_chunked_refresh(bool on) { chunked_refresh_ = on; }
    static bool wide_kernel_available(); ///< the CPU runs rows_avx2
    /// Points from a deep fallback or with h > 0.05 R.
    long long deep_contacts() const { return deep_contacts_; }
    /// Contacting pairs the last compute took through the register path (certified through:
    /// certified_contact and certified_pair_points, no search); the others ran collide().
    std::size_t register_path_pairs() const { return register_path_pairs_; }
    /// Per grain, the bounding radius (size times its shape's) the last compute used.
    const std::vector<double>& bounds() const { return bound_; }
    /// Per grain, its motion clock (how far its separations can have moved since the run began).
    const std::vector<double>& motion_clocks() const { return clock_; }

private:
    /// Pairs per chunk of the pair loop: before each, the refresh writes the blocks of the grains
    /// the chunk reads (refresh_need_), so that they are written just before they are read.
    static constexpr int refresh_chunk = 64;
    /// What the pair loop reads and writes per grain, as raw pointers (see compute_grains).
    struct PairArrays {
        const Vec2* x;
        const Vec2* v;
        const double* omega;
        Vec2* f;
        double* torque;
        const double* bound;
        const double* cos;
        const double* sin;
    };
    /// What a pair adds to the step's diagnostics: its largest h / r_min, its deep points.
    struct PairTally {
        double overlap = 0.0;
        int deep = 0;
        bool switched = false; ///< the reference edge changed
    };
    /// Grain i of a pair as the pair kernel reads it (its force and torque stay in memory, read
    /// and written by each pair in list order).
    struct PairOwner {
        PackedVec2 x, v;
        double omega, cos, sin, bound;
        int index;
    };
    /// Per grain, the padded structure of arrays of the narrow phase (PolygonView::soa), written
    /// for grains of at most soa_width vertices; 64-byte aligned so a block spans 4 cache lines.
    struct alignas(64) SoaBlock {
        double value[soa_stride];
    };
    /// A grain as the pair kernel reads its partners, one cache line: copied from the grains'
    /// arrays by the refresh, so that a partner costs one line and one base pointer instead of
    /// six (its vertex count included).
    struct alignas(64) PairGrain {
        Vec2 x, v;
        double omega, bound;
        int vertices;
    };
    /// What a row adds to the step's diagnostics, and the springs it wrote in place.
    struct LoopTally {
        double overlap = 0.0;
        long long deep = 0, switches = 0;
        std::size_t springs = 0;
        std::size_t register_path = 0; ///< pairs certified through (certified_contact)
    };
    /// What the pair kernel reads of the style and the scene, copied into the kernel's locals:
    /// a store of a spring count (a byte) may alias any member, after which the compiler would
    /// reload each one from the object.
    struct PairContext {
        PolygonPairHistory::Record* records;
        ShadowCertificate* certificates;
        const double* damping;
        const SoaBlock* soa;
        const PairGrain* grains;
        const int* row; ///< per neighbour pair, its grain i (the list's row)
        const int* partner;
        int pair_count;
        const int* refresh_need; ///< per chunk of refresh_chunk pairs: grains refreshed before it
        ContactLaw law;
        const double* grain_mu;
        bool mu_override;
        bool certify;
        NormalMode mode;
        double alert;
    };
    template <bool Friction, bool Record> void compute_grains(double spring_dt);
    /// How far the register path took a neighbour pair: done (beyond reach or still separated:
    /// its springs cleared), its ends computed (certified through), or the general path's.
    enum class PairFront { done, ends, general };
    /// A neighbour pair as the register path holds it between its front and its law.
    struct RegisterPair {
        PairOwner gi;
        ContactEnds ends; ///< when the front answered PairFront::ends
        int j = 0, p = 0;
    };
    /// Neighbour pair p: the reach test, the still-separated test and, for a pair certified
    /// through, its ends (certified_contact), in q. a and c are the caller's locals (all_pairs
    /// copies the style's arrays once).
    template <bool Friction>
    [[gnu::always_inline]] PairFront pair_front(const PairArrays& a, const PairContext& c, int p,
                                                RegisterPair& q);
    /// Whether last step's springs of the pair are its penetrating ends' in order
    /// (match_in_order's common answer), and then their elongations, in xi.
    template <bool Friction>
    [[gnu::always_inline]] static bool springs_in_order(const PolygonPairHistory::Record& rec,
                                                        const ContactEnds& e, Lanes& xi);
    /// A pair whose front answered `front`, alone: its law in registers, or the general path.
    template <bool Friction, bool Record>
    [[gnu::always_inline]] void pair_alone(const PairArrays& a, const PairContext& c,
                                           PairFront front, const RegisterPair& q, double spring_dt,
                                           ShadowPoint* pts, LoopTally& row);
    template <bool Friction, bool Record>
    [[gnu::always_inline]] void pair_general(const PairArrays& a, const RegisterPair& q,
                                             double spring_dt, ShadowPoint* pts, LoopTally& row);
    /// Every neighbour pair in list order: the pair loop's out-of-line function (its registers
    /// are its own), with the register path inlined.
    template <bool Friction, bool Record>
    LoopTally rows(const PairArrays& a, const PairContext& context, double spring_dt,
                   ShadowPoint* pts);
    /// rows compiled for AVX2 (the same operations, so the same forces), chosen when the CPU
    /// has it.
    template <bool Friction, bool Record>
    LoopTally rows_avx2(const PairArrays& a, const PairContext& context, double spring_dt,
                        ShadowPoint* pts);
    /// The loop of rows and rows_avx2.
    template <bool Friction, bool Record>
    [[gnu::always_inline]] LoopTally all_pairs(const PairArrays& a, const PairContext& context,
                                               double spring_dt, ShadowPoint* pts);
    /// Pair (i, j) in slot `slot` by the full narrow phase (collide) and pair_points: every pair
    /// that is not certified through, or whose springs need matching.
    template <bool Friction, bool Record>
    PairTally general_pair(const PairArrays& a, int i, int j, std::size_t slot, double spring_dt,
                           ShadowPoint* pts);
    /// The law at the points of pair p (i, j) that collide() wrote (Points > 0: their count).
    template <bool Friction, bool Record, int Points>
    PairTally pair_points(const PairArrays& a, const ShadowPoint* pts, int count, int i, int j,
                          std::size_t p, double gn, double spring_dt);
    /// The law at the ends of a pair certified through whose springs are in order
    /// (springs_in_order, xi), written to the grains and the record.
    template <bool Friction, bool Record>
    void certified_pair_points(const PairArrays& a, const PairContext& c, const RegisterPair& q,
                               Lanes xi, double spring_dt, LoopTally& tally);
    /// The same for two such pairs at once (their laws in the four lanes of one vector), q's
    /// sums written before r's.
    template <bool Friction, bool Record>
    void certified_pair_points(const PairArrays& a, const PairContext& c, const RegisterPair& q,
                               Lanes xi_q, const RegisterPair& r, Lanes xi_r, double spring_dt,
                               LoopTally& tally);
    /// A pair's law, lanes computed, written: the grains' sums, the springs, the tally.
    template <bool Friction, bool Record>
    void write_pair(const PairArrays& a, const PairContext& c, const RegisterPair& q,
                    const EndsLaw<Lanes>& w, LoopTally& tally);
    template <bool Friction, bool Record>
    PairTally deep_pair_points(PairArrays a, const ShadowPoint* pts, int count, int i, int j,
                               std::size_t p, double gn, double spring_dt);
    template <bool Friction, bool Record> void compute_walls(double spring_dt);
    void size_buffers();
    /// The step's refresh, first part: cos and sin, the bounds and (every grain a full block)
    /// the motion clocks. The blocks and PairGrain records are written by refresh_range, chunk
    /// by chunk inside the pair loop, and the rest after it (compute_grains): until then they
    /// hold last step's grains.
    void refresh_polygons();
    /// The refresh's pass over the grains: blocks, PairGrain records and the motion clocks (or,
    /// ClocksDone, the clocks advanced before by advance_clocks_avx2 copied into the blocks).
    /// Compiled for the baseline and for AVX2: the same operations, so the same blocks bit for
    /// bit.
    template <bool ClocksDone> void refresh_grains(std::size_t begin, std::size_t end);
    template <bool ClocksDone> void refresh_grains_avx2(std::size_t begin, std::size_t end);
    template <bool ClocksDone>
    [[gnu::always_inline]] void refresh_loop(std::size_t begin, std::size_t end);
    /// Grains [begin, end) through refresh_grains (the variant refresh_polygons chose).
    void refresh_range(std::size_t begin, std::size_t end);
    double match_tolerance(int i) const; ///< spring matching's reach: 5% of the shortest edge
    PolygonView view(int i) const; ///< grain i as the narrow phase sees it (after the refresh)
    void restore_saved_state();
    void update_pair_damping();

    PairCoefficients coeff_;
    NormalMode mode_ = NormalMode::vertex_edge;
    double alert_ = 0.0;
    double hysteresis_ = -1.0; ///< < 0: the geometry's default (1e-6 x reference edge length)

    PolygonPairHistory history_;  ///< per neighbour pair: narrow-phase state and springs
    ContactHistory wall_history_; ///< grain-wall springs, slot = 4 * grain + side
    /// Per neighbour pair, g_n = 2 zeta sqrt(k_n m_eff) of the law, kept until the list, a mass
    /// or the law changes (the pair loop then waits for no division or square root).
    std::vector<double> pair_damping_;
    std::vector<double> damping_mass_; ///< the masses pair_damping_ was computed with
    double damping_law_ = -1.0;        ///< and 2 zeta sqrt(k_n)
    long long damping_builds_ = -1;    ///< and the list's build
    long long builds_seen_ = -1;
    long long init_step_ = -1;
    bool setup_pending_ = false;
    bool mu_override_ = false;
    double max_overlap_ = 0.0;
    long long springs_created_ = 0, reference_switches_ = 0, deep_contacts_ = 0;
    std::size_t register_path_pairs_ = 0;
    bool deep_warned_ = false;

    // World-frame polygons, refreshed once per step (CSR by grain).
    std::vector<int> vertex_first_;
    std::vector<Vec2> vertex_, normal_;
    std::vector<double> length_;
    std::vector<double> offset_;    ///< normal.(vertex - centre) per edge (the SAT's edge bound)
    std::vector<double> inradius_;  ///< min of offset_ per grain
    std::vector<double> cos_, sin_; ///< of each grain's angle, one vectorised pass per step
    std::vector<double> bound_;     ///< bounding radius of each grain now
    std::vector<ShapeBlock> shape_block_; ///< per shape of soa_width vertices, its body frame
    std::vector<double> shape_radius_;    ///< per grain, its shape's bounding radius
    // What bound_ and shape_radius_ were computed from (refresh_polygons recomputes them when the
    // sizes or the shapes differ), and their largest bound.
    std::vector<double> bounds_size_;
    std::vector<int> bounds_shape_;
    double bounds_rmax_ = 0.0;
    bool bounds_valid_ = false;
    bool all_full_blocks_ = false;      ///< every grain has soa_width vertices
    std::vector<double> shortest_edge_; ///< per shape, at unit size
    std::vector<SoaBlock> soa_;
    std::vector<PairGrain> pair_grain_; ///< per grain, written by the refresh
    std::vector<int> pair_row_;         ///< per neighbour pair, its row (grain i)
    std::vector<int> refresh_need_;     ///< per chunk of pairs, 1 + the largest grain it reads
    std::size_t refreshed_ = 0;         ///< grains whose block this step's refresh wrote
    double refresh_arm_ = 0.0;
    bool refresh_clocks_ = false, refresh_clocks_done_ = false;
    bool chunked_refresh_ = true;
    long long pair_row_builds_ = -1; ///< the list's build pair_row_ is of
    // Motion clock per grain (set_soa_clock) and the state it was last advanced from.
    std::vector<double> clock_, turn_;
    std::vector<Vec2> clock_x_;
    std::vector<double> clock_theta_, clock_size_;
    double clock_rmax_ = 0.0;
    bool clock_sizes_current_ = false; ///< clock_size_ holds the sizes of the last refresh
    bool certify_ = true;
    bool wide_kernel_ = false; ///< rows_avx2 (set by the constructor when the CPU has AVX2)
    std::vector<ShadowCertificate> certificates_; ///< per neighbour pair (collide's)
    WallCandidates wall_candidates_;              ///< grains near each wall, chosen at rebuilds

    // Restart: springs and states keyed by grain tags, turned back into slots at the next compute
    // (the neighbour list of the restarted run need not be the one that was saved).
    struct SavedSpring {
        int tag_i = 0, tag_j = 0; ///< tag_j < 0: wall side -1 - tag_j
        Spring spring;
    };
    struct SavedState {
        int tag_i = 0, tag_j = 0;
        ShadowState state;
    };
    std::vector<SavedSpring> saved_springs_;
    std::vector<SavedState> saved_states_;
    bool restore_pending_ = false;
};

} // namespace granula
