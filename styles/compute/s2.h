#pragma once
// compute ID group s2 [triangles full|interior]
// compute_modify ID reference            (re-takes the reference state now)
//
// The shear-localisation indicator S2 of the study (doc/model/observables.md; Szarf et al. 2011,
// after Combe & Richefeu): the grain centres of the group are triangulated (the complete Delaunay
// triangulation of their convex hull, CGAL's, exact predicates) in a reference state. Triangles
// counted: `full` every one of nonzero reference area; `interior` (default) those minus the
// boundary slivers, peeled from the hull inwards: a triangle with an edge on the boundary of the
// remaining set and a smallest angle below sliver_angle (10 degrees) goes, exposing its
// neighbours in turn (doc/styles/compute/s2.md: why, and the counts on a study sample).
// Each triangle T counted gets the displacement gradient
// G = [du1 du2] [dX1 dX2]^-1 of its corners between the reference and the current state (dX: its
// reference edges from corner 0, du: the displacement differences), its small-strain tensor
// eps = (G + G^T) / 2 with principal values eps_I >= eps_II, and its deviatoric invariant
//     I_d = eps_I - eps_II = sqrt((eps_xx - eps_yy)^2 + 4 eps_xy^2).
// Then, over the Nt triangles,
//     S2 = (1/Nt) (sum I_d)^2 / sum I_d^2,
// which is 1 for a homogeneous strain and f when I_d is uniform on a fraction f of the triangles
// and 0 elsewhere. S2 = 0 when no triangle is strained.
//
// The reference is the state when the compute is created (or, when the group is empty then, the
// first run's setup), kept by grain TAG so it survives the re-sorting of rows; compute_modify
// ID reference takes a new one; the rule is an argument, so both survive a restart.
//
// Output: scalar S2; vector [1] S2  [2] Nt  [3] mean I_d  [4] Delaunay triangles excluded (zero
// area or peeled). Creating a reference logs the counts. Per triangle (dumps): triangles(),
// deviatoric_strain(), reference_positions(), current_positions(). Dimensionless.
// Cost: the triangulation once per reference (O(N log N)); each evaluation O(N).
#include "api/Style.h"
#include "core/Vec2.h"

#include <array>
#include <cstdint>
#include <vector>

namespace granula {

class S2Compute : public Compute {
public:
    S2Compute(Simulation& sim, const std::string& id, const std::string& group, const Args& args);
    void init() override;
    bool has_scalar() const override { return true; }
    std::size_t vector_size() const override { return 4; }
    void modify(const Args& args) override;

    /// Takes the current positions of the group's grains as the reference and triangulates them.
    void take_reference();

    /// Corners of each triangle as REFERENCE ROWS: indices into reference_positions() (and
    /// current_positions()); the grains are those of the group at the reference, in the row
    /// order the grains had then.
    const std::vector<std::array<int, 3>>& triangles() const { return triangles_; }
    /// I_d per triangle for the current step (computed on demand, cached per step).
    const std::vector<double>& deviatoric_strain();
    /// Grain centres at the reference, one per reference row.
    const std::vector<Vec2>& reference_positions() const { return reference_; }
    /// Grain centres now, one per reference row (same indexing as reference_positions()).
    const std::vector<Vec2>& current_positions();
    /// Tags of the reference rows.
    const std::vector<int>& reference_tags() const { return tags_; }

    /// S2 of a list of per-triangle I_d (0 when all are zero).
    static double s2_index(const std::vector<double>& deviatoric);

    /// Which Delaunay triangles count (keyword `triangles`).
    enum class Rule { full, interior };
    Rule rule() const { return rule_; }
    /// Boundary triangles whose smallest angle is below this (degrees) are peeled by `interior`.
    static constexpr double sliver_angle = 10.0;
    /// Triangles of the Delaunay triangulation left out (zero area, or peeled slivers).
    std::size_t excluded() const { return excluded_; }
    /// Smallest angle (degrees) of the triangles kept (0 when none).
    double smallest_kept_angle() const { return smallest_kept_; }

    void write_state(BinaryWriter& out) const override;
    void read_state(BinaryReader& in) override;

protected:
    double compute_scalar() override;
    void compute_vector(std::vector<double>& out) override;

private:
    void update();
    void triangulate();
    std::uint32_t bit_ = 1;
    Rule rule_ = Rule::interior;
    std::size_t excluded_ = 0;
    double smallest_kept_ = 0.0;
    bool have_reference_ = false;
    std::vector<int> tags_;
    std::vector<Vec2> reference_, current_;
    std::vector<std::array<int, 3>> triangles_;
    /// Per triangle: inverse of the reference edge matrix [dX1 dX2], row-major.
    std::vector<std::array<double, 4>> inverse_;
    std::vector<double> deviatoric_;
    std::vector<int> row_of_tag_;
    long long computed_ = -1;
    double s2_ = 0.0, mean_ = 0.0;
};

} // namespace granula
