#pragma once
// The contact table: one row per contact POINT carrying force this step, written by the pair style
// and read by computes and dumps (z*, contact types, orientations, stresses, force chains).
// Rows are recorded only when some compute or dump asked for them, so a run that needs none
// pays nothing.
#include "core/Vec2.h"

#include <cstdint>
#include <vector>

namespace granula {

/// What kind of contact a point belongs to. Polygons: corner-edge or edge-edge. Clumps: the
/// study's classes (i)-(iv) are derived per neighbour pair by the contacts compute.
enum class ContactType : std::uint8_t { disc = 0, corner_edge = 1, edge_edge = 2 };

struct ContactPoint {
    int i = 0;                 ///< grain row (the lower tag of the pair)
    int j = 0;                 ///< grain row, or -1 - side for a wall
    std::uint32_t feature = 0; ///< member pair (clumps) or feature pair (polygons)
    Vec2 x;                    ///< contact point, world frame
    Vec2 n;                    ///< unit normal from i to j
    double overlap = 0.0;      ///< h > 0
    double fn = 0.0;           ///< normal force on j along n (>= 0)
    double ft = 0.0;           ///< tangential force on j along t = perp(n)
    ContactType type = ContactType::disc;
    std::uint8_t points_in_pair = 1; ///< contact points of this pair of grains this step
    bool sliding = false;            ///< at the Coulomb limit

    bool with_wall() const { return j < 0; }
    int wall_side() const { return -1 - j; }
    /// Total force on j.
    Vec2 force() const { return fn * n + ft * perp(n); }
};

struct ContactTable {
    bool record = false; ///< set at run setup when a compute or dump reads the table
    long long step = -1; ///< the step whose contacts the rows hold
    std::vector<ContactPoint> points;

    void clear() { points.clear(); }
};

} // namespace granula
