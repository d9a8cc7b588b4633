#pragma once
// The grains that may touch each wall, chosen at neighbour-list rebuilds: a pair style scans only
// those instead of every grain against every wall each step. A grain is a candidate of a wall when
// its centre is within its bounding radius + skin + reach of the wall line. Between selections no
// grain moves more than skin / 2 (the list's rebuild criterion) and no wall is allowed to move more
// than skin / 2 (a wall that did triggers a new selection), so every grain within bounding radius +
// reach of a wall is among its candidates. Lists are in increasing row order, as a scan of all
// grains would visit them, so the forces sum in the same order.
#include "grains/Grains.h"
#include "grains/Walls.h"
#include "neighbor/NeighborList.h"

#include <cmath>
#include <vector>

namespace granula {

class WallCandidates {
public:
    /// Forgets the selection (grains or walls may have been changed by the deck).
    void invalidate() { build_ = -1; }
    /// Selects again if the list was rebuilt or a wall moved by more than half the skin.
    /// bound: each grain's bounding radius; reach: a contact distance beyond touching (alert).
    void update(const Grains& g, const Box& box, const NeighborList& nl,
                const std::vector<double>& bound, double reach = 0.0) {
        const double skin = nl.skin_used;
        bool stale = nl.builds != build_ || reach != reach_;
        for (int side = 0; side < 4 && !stale; ++side)
            stale = box.wall[side].exists &&
                    std::abs(box.wall[side].position - position_[side]) > 0.5 * skin;
        if (!stale) return;
        const int n = static_cast<int>(g.count());
        for (int side = 0; side < 4; ++side) {
            auto& list = grains_[side];
            list.clear();
            const Wall& wall = box.wall[side];
            position_[side] = wall.position;
            if (!wall.exists) continue;
            const double sign = (side == xlo || side == ylo) ? 1.0 : -1.0;
            for (int i = 0; i < n; ++i) {
                const double coord = side < 2 ? g.x[i].x : g.x[i].y;
                if (sign * (coord - wall.position) < bound[i] + skin + reach) list.push_back(i);
            }
        }
        build_ = nl.builds;
        reach_ = reach;
    }
    /// Candidates of wall `side`, in increasing row order.
    const std::vector<int>& operator[](int side) const { return grains_[side]; }

private:
    std::vector<int> grains_[4];
    double position_[4] = {};
    double reach_ = 0.0;
    long long build_ = -1;
};

} // namespace granula
