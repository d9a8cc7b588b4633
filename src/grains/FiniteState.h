#pragma once
// Non-finite state (NaN, infinity) is a blown-up run: the run loop stops on the step it appears,
// and no file writer (restart, data, dump) stores it without an error.
#include "grains/Grains.h"
#include "grains/Walls.h"

#include <cmath>
#include <cstddef>
#include <fmt/format.h>
#include <string>

namespace granula {

/// Whether every grain's velocity and angular velocity is finite: one pass with independent sums
/// (a NaN or infinity makes its sum non-finite), cheap enough for every step. Positions and
/// orientations follow from them, so a broken state shows here first.
inline bool velocities_finite(const Grains& g) {
    const std::size_t n = g.count();
    const Vec2* v = g.v.data();
    const double* w = g.omega.data();
    double sx = 0.0, sy = 0.0, sw = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
        sx += v[i].x;
        sy += v[i].y;
        sw += w[i];
    }
    return std::isfinite(sx + sy + sw);
}

/// "" when the grains and walls are finite, else what is not: "grain 12 has a non-finite
/// position (nan, 0.1)".
inline std::string non_finite_state(const Box& box, const Grains& g) {
    for (int s = 0; s < 4; ++s)
        if (!std::isfinite(box.wall[s].position) || !std::isfinite(box.wall[s].velocity))
            return fmt::format("wall {} has a non-finite position or velocity ({:g}, {:g})",
                               Box::name(s), box.wall[s].position, box.wall[s].velocity);
    for (std::size_t i = 0; i < g.count(); ++i) {
        const char* what = nullptr;
        if (!std::isfinite(g.x[i].x) || !std::isfinite(g.x[i].y))
            what = "position";
        else if (!std::isfinite(g.v[i].x) || !std::isfinite(g.v[i].y))
            what = "velocity";
        else if (!std::isfinite(g.theta[i]))
            what = "orientation";
        else if (!std::isfinite(g.omega[i]))
            what = "angular velocity";
        if (what)
            return fmt::format("grain {} has a non-finite {} (x = ({:g}, {:g}), v = ({:g}, {:g}))",
                               g.tag[i], what, g.x[i].x, g.x[i].y, g.v[i].x, g.v[i].y);
    }
    return {};
}

} // namespace granula
