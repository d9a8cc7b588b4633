#pragma once
// pair_style clump: rigid aggregates of overlapping discs (a disc is a clump of one).
//
// Contacts are found disc against disc between different grains; each touching member pair is one
// contact point with its normal along the line of centres, overlap h = r_a + r_b - |x_b - x_a|,
// and its own tangential spring, kept while that point stays in contact (doc/model/contact-law.md).
// Grain-wall contacts: each member disc against each wall line (a wall has infinite mass).
//
// Syntax:  pair_style clump
//          pair_coeff * * kn K [kt K | ktkn R] [mu M] [damping Z]
//          pair_coeff * wall kn K ...
// Units: kn, kt in N/m (per unit thickness), damping as a fraction of critical (pair's m_eff).
//
// Only what the scene needs runs: scenes of plain discs take a disc path without member
// bookkeeping; frictionless runs (mu = 0) keep no tangential springs; the contact table is written
// only when a compute or dump reads it.
#include "api/Style.h"
#include "contact/ContactHistory.h"
#include "contact/PairCoefficients.h"
#include "neighbor/WallCandidates.h"

namespace granula {

class ClumpPair : public Pair {
public:
    ClumpPair(Simulation& sim, const Args& args);
    void coeff(const Args& args) override;
    void init() override;
    void compute() override;
    double normal_stiffness() const override { return coeff_.grain.kn; }
    void reset_history() override;
    double max_relative_overlap() const override { return max_overlap_; }
    void write_state(BinaryWriter& w) const override;
    void read_state(BinaryReader& r) override;

    const PairCoefficients& coefficients() const { return coeff_; }
    /// Tangential springs written by the last compute (grain-grain + grain-wall points).
    std::size_t spring_count() const { return history_.size() + wall_history_.size(); }

private:
    template <bool Discs, bool Friction, bool Record> void compute_grains(double spring_dt);
    template <bool Discs, bool Friction, bool Record> void compute_walls(double spring_dt);
    void refresh_members();
    void size_buffers();

    PairCoefficients coeff_;
    ContactHistory history_;      ///< grain-grain springs, one slot per neighbour pair
    ContactHistory wall_history_; ///< grain-wall springs, slot = 4 * grain + side
    long long builds_seen_ = -1;
    /// Step at the last init(): a compute at that step is the run's setup, which must not add a
    /// step's tangential displacement to the springs (the step's motion was already counted).
    long long init_step_ = -1;
    bool setup_pending_ = false;
    bool all_discs_ = true;
    bool mu_override_ = false;
    int max_members_ = 1;
    double max_overlap_ = 0.0;
    /// Bounding radius of each grain now (size * shape radius): grains may grow between rebuilds.
    std::vector<double> bound_;
    /// Grains that can touch each wall before the next reselection: those within their bounding
    /// radius + skin of the wall at selection time. Between neighbour rebuilds a grain moves and
    /// grows less than skin/2 in all; reselecting also when a wall has moved skin/2 keeps every
    /// possible wall contact in the list, so the scan is O(grains near walls), not O(N).
    WallCandidates wall_candidates_; ///< grains near each wall, chosen at list rebuilds
    // World-frame member discs, refreshed once per step (CSR by grain).
    std::vector<int> member_first_;
    std::vector<Vec2> member_x_;
    std::vector<double> member_r_;
    std::vector<double> cos_, sin_; ///< of each grain's angle, this step
};

} // namespace granula
