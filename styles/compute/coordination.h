#pragma once
// compute ID group coordination [walls no|yes] [points compressive|all]
//
// The coordination number z* of the study (doc/model/observables.md; Szarf et al. 2011, sec. 3.1):
//     z* = (1/N*) sum over backbone grains of k_g,      N* = number of backbone grains
// where k_g is the number of compressive NEIGHBOUR contacts of grain g (a pair of grains with at
// least one contact point carrying fn > 0, counted once whatever its number of points) and the
// backbone is what is left after removing rattlers iteratively: a grain with k_g < 2 is removed,
// its neighbours lose that contact, and removal repeats until every remaining grain has k_g >= 2.
// A chain of grains hanging off the backbone is thus removed link by link.
//
// Wall contacts do not count by default (the study: grains only). `walls yes` counts a wall as a
// neighbour (once per wall, whatever the points): such a grain may then keep its place in the
// backbone through the wall, but walls are never grains of the average.
//
// Output: scalar z*; vector
//   [1] z*   (rattlers removed)          [2] z = (sum of k_g)/N over every grain of the group
//   [3] rattler fraction (N - N*)/N      [4] Zc = compressive contact POINTS per backbone grain
//   [5] N* (backbone grains)             [6] neighbour contacts inside the backbone
// Per grain (dumps): rattler_flags(), neighbour_counts(). Dimensionless.
#include "api/Style.h"
#include "styles/compute/contact_pairs.h"

#include <cstdint>
#include <vector>

namespace granula {

class CoordinationCompute : public Compute {
public:
    CoordinationCompute(Simulation& sim, const std::string& id, const std::string& group,
                        const Args& args);
    void init() override;
    bool needs_contacts() const override { return true; }
    bool has_scalar() const override { return true; }
    std::size_t vector_size() const override { return 6; }

    /// Per grain row, for the current step: 1 for a rattler of the group, 0 otherwise (backbone
    /// grains and grains outside the group). Rows are those of sim.grains now (they are
    /// re-sorted at neighbour rebuilds: read the flags in the step they were made).
    const std::vector<std::uint8_t>& rattler_flags();
    /// Per grain row: compressive neighbour contacts before rattler removal (walls per `walls`).
    const std::vector<int>& neighbour_counts();
    /// Per grain row: neighbour contacts left in the backbone (0 for rattlers).
    const std::vector<int>& backbone_counts();
    bool counts_walls() const { return walls_; }

protected:
    double compute_scalar() override;
    void compute_vector(std::vector<double>& out) override;

private:
    void update();
    bool walls_ = false;
    PointSelection selection_ = PointSelection::compressive;
    std::uint32_t bit_ = 1;
    long long computed_ = -1; ///< sim.serial of the last update
    NeighbourContacts pairs_;
    std::vector<std::uint8_t> rattler_;
    std::vector<int> count0_, count_, queue_;
    std::vector<int> adj_first_, adj_;
    std::vector<double> result_;
};

} // namespace granula
