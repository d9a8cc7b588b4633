#pragma once
// The grains of a scene: one row per rigid grain, stored column by column so the hot loops
// stream through exactly the fields they use. A grain is an instance of a shape from the shape
// table, scaled by `size` (its ex-circle radius R1 when the shape is one of the study's families,
// which are stored at unit ex-circle radius).
#include "core/Vec2.h"

#include <cstdint>
#include <vector>

namespace granula {

struct Grains {
    // Kinematics (world frame).
    std::vector<Vec2> x;       ///< centre of mass [m]
    std::vector<Vec2> v;       ///< velocity [m/s]
    std::vector<double> theta; ///< orientation [rad]
    std::vector<double> omega; ///< angular velocity [rad/s]
    // Loads, zeroed every step before the pair and the walls add theirs.
    std::vector<Vec2> f;        ///< force [N/m]
    std::vector<double> torque; ///< torque about the centre [N]
    // Inertia (per unit thickness).
    std::vector<double> mass;    ///< [kg/m]
    std::vector<double> inertia; ///< about the centre of mass [kg m]
    // Identity.
    std::vector<int> shape;          ///< row in the shape table
    std::vector<double> size;        ///< scale applied to the shape [m]
    std::vector<double> density;     ///< [kg/m^3]
    std::vector<int> tag;            ///< user-visible id, 1-based, stable across sorting
    std::vector<std::uint32_t> mask; ///< group bits; bit 0 is group "all"
    std::vector<double> mu;          ///< friction coefficient override (<0: the pair's value)

    std::size_t size_count() const { return x.size(); }
    std::size_t count() const { return x.size(); }

    /// Appends one grain; mass and inertia are given (the caller knows the shape).
    std::size_t add(Vec2 pos, double angle, int shape_row, double scale, double rho, double m,
                    double I, int id) {
        x.push_back(pos);
        v.push_back({});
        theta.push_back(angle);
        omega.push_back(0.0);
        f.push_back({});
        torque.push_back(0.0);
        mass.push_back(m);
        inertia.push_back(I);
        shape.push_back(shape_row);
        size.push_back(scale);
        density.push_back(rho);
        tag.push_back(id);
        mask.push_back(1u);
        mu.push_back(-1.0);
        return x.size() - 1;
    }

    /// Reorders every column by `order` (new row r takes old row order[r]).
    void permute(const std::vector<std::size_t>& order);

    void clear() { *this = Grains{}; }
};

} // namespace granula
