#pragma once
// Verlet list over bounding circles (centred on the centres of mass, so rotation never moves them),
// built from a cell grid, half list (j > i by row), in a deterministic order. Rebuilt only when
// some pair could have closed the skin: 2 (max displacement + max growth of a bounding radius)
// exceeds the skin since the last build (grain expansion counts as growth).
#include "core/Vec2.h"

#include <cstdint>
#include <vector>

namespace granula {

struct Grains;
struct Shapes;
struct Box;

struct NeighborSettings {
    double skin = -1.0; ///< < 0: a default of 0.3 times the smallest bounding radius
    int every = 1;      ///< check every N steps
    int delay = 0;      ///< never rebuild before N steps since the last build
    bool check = true;  ///< false: rebuild every `every` steps regardless of displacement
};

class NeighborList {
public:
    NeighborSettings settings;

    /// Builds the list now (also sets the reference positions for the displacement check).
    void build(const Grains& grains, const Shapes& shapes, const Box& box);
    /// True when the list must be rebuilt before computing forces at this step.
    bool needs_rebuild(const Grains& grains, const Shapes& shapes, long long step) const;
    /// Forces a rebuild at the next check (grains added, moved by hand, sorted...).
    void invalidate() { valid_ = false; }
    bool valid() const { return valid_; }

    // CSR half list: neighbours of grain i are partner[first[i] .. first[i+1]).
    std::vector<int> first;
    std::vector<int> partner;
    std::size_t pair_count() const { return partner.size(); }
    /// For each pair of the current list, its index in the previous list (-1 when new): lets the
    /// pair style carry tangential springs across a rebuild.
    std::vector<int> previous_index;

    std::vector<double> bounding_radius; ///< per grain, world scale (size * shape radius)
    double skin_used = 0.0;
    long long builds = 0;
    long long last_build_step = -1;
    std::vector<int> cell_of_grain; ///< cell index at the last build (spatial sorting)

private:
    bool valid_ = false;
    std::vector<Vec2> x_at_build_;
    std::vector<double> size_at_build_, radius_at_build_;
    // Scratch for the cell grid, kept to avoid allocation in later builds.
    std::vector<int> cell_head_, cell_next_;
    std::vector<int> old_first_, old_partner_;
};

} // namespace granula
