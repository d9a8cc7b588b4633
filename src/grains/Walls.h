#pragma once
// The box: four rigid walls, each an infinite-mass line that moves only along its normal.
// Walls are kinematic: fixes (servo, biaxial) set their velocities, the run loop moves them.
#include "core/Vec2.h"

#include <array>
#include <string>

namespace granula {

enum WallSide : int { xlo = 0, xhi = 1, ylo = 2, yhi = 3 };

struct Wall {
    double position = 0.0;      ///< x of an x-wall, y of a y-wall [m]
    double velocity = 0.0;      ///< along the axis [m/s]
    double force = 0.0;         ///< normal force the grains push on it, outward positive [N/m]
    double shear = 0.0;         ///< tangential force on it [N/m]
    int contacts = 0;           ///< contact points touching it this step
    double stiffness_sum = 0.0; ///< sum of k_n over its contact points (servo gains)
    double damping_sum = 0.0;   ///< sum of the normal viscous g_n over its points (servo gains)
    bool exists = false;
};

struct Box {
    std::array<Wall, 4> wall;
    bool defined = false;

    /// Inward unit normal of a wall.
    static constexpr Vec2 normal(int side) {
        switch (side) {
        case xlo:
            return {1, 0};
        case xhi:
            return {-1, 0};
        case ylo:
            return {0, 1};
        default:
            return {0, -1};
        }
    }
    double width() const { return wall[xhi].position - wall[xlo].position; }
    double height() const { return wall[yhi].position - wall[ylo].position; }
    double area() const { return width() * height(); }
    /// Length of a wall: the distance between the two walls perpendicular to it.
    double length(int side) const { return side < 2 ? height() : width(); }
    /// Stress on a wall: normal force per unit length [N/m], compressive positive.
    double stress(int side) const { return wall[side].force / length(side); }

    static const char* name(int side) {
        static const char* names[4] = {"xlo", "xhi", "ylo", "yhi"};
        return names[side];
    }
    /// -1 when the word is not a wall name.
    static int side_from_name(const std::string& word) {
        for (int s = 0; s < 4; ++s)
            if (word == name(s)) return s;
        return -1;
    }
};

} // namespace granula
