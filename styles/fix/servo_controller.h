#pragma once
// The stress controller of a kinematic wall, shared by fix servo/wall and fix biaxial.
//
// Law (PFC's servo, with the gain taken from the wall's own contacts): a wall of length L carrying
// the normal force F from contact points of summed normal stiffness K = sum k_n and summed normal
// viscous coefficient C = sum g_n moves OUTWARD (away from the grains) at
//     u = g (F - S L) / (K dt + C),      |u| <= vmax,
// where |u| <= 10 vmax instead once the wall carries F >= S L / 2 (it then presses on a packing
// and is no longer impacting loose grains: the larger limit lets it follow a rearranging packing).
// A wall with no contact moves toward the grains at vmax when S > 0 (stays still when S <= 0).
//
// Why it is stable (doc/styles/fix/servo_wall.md): with the grains held still, a wall moving at u
// for one step changes its force by -(K dt + C) u: K u dt from the springs, C u from the contact
// damping, which responds to the wall's speed at once and lasts only while it moves. The error
// then obeys e' = (1 - g) e + g c e_before, c = C / (K dt + C) < 1, whose roots lie inside the unit
// circle for 0 < g < 2 / (1 + c): for every damping when g <= 1. Leaving C out
// (a gain from K alone) overshoots by the factor 1 + C / (K dt) = 1 + 2 zeta sqrt(m/k_n) / dt, ~7
// at zeta = 0.3, dt = 0.1 sqrt(m/k_n): the wall then chatters at +-vmax. Grains that yield make the
// effective stiffness smaller than K, which only lowers the factor. The wall lags the contact
// force, which acts on the grains touching it as a viscous force of coefficient (K dt + C) / g: it
// removes energy, never adds it.
//
// Default maximum speed (default_wall_speed): vmax = min(1e-4 <d> sqrt(k_n / <m>),
// sqrt(1000) 1e-4 <d> sqrt(S / <m>)), i.e. 1e-4 mean diameters per contact time sqrt(<m>/k_n) up
// to kappa = k_n / S = 1000, and for stiffer grains the speed that keeps the approach's inertial
// number 2 vmax / L sqrt(<m>/S) that of kappa = 1000. A grain hit at vmax takes a contact force
// k_n h ~ vmax sqrt(<m> k_n) <= 1e-4 k_n <d>, a tenth of the mean contact force S <d> at kappa =
// 1000. With the speed growing as sqrt(k_n), 150 loose discs at kappa = 10000 jammed at an inertial
// number sqrt(10) higher, crept, and a collapse took a wall 6.7% off its target during the hold.
//
// The integral (integral_fraction) acts on the box size only, never on the rigid translation of
// two opposite walls with the packing: there no contact is strained, nothing restores, and an
// integral would keep walls and packing drifting (seen: 150 clumps drifting at 2e-3 m/s with the
// stresses exact). Its stability is derived in doc/styles/fix/servo_wall.md.
//
// Units (2D, per unit thickness): S and F/L in N/m, F in N/m, k_n and K in N/m, C in N s/m,
// dt in s, u and vmax in m/s.
#include "core/Error.h"
#include "grains/Walls.h"
#include "run/Simulation.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <span>
#include <string>

namespace granula {

/// Integral gain b of fix biaxial's lateral walls: they move out steadily while the sample
/// dilates, and the integral removes the proportional law's steady lag (C / g) u / L there. Fix
/// servo/wall has none unless a deck asks (`integral B`): holding a packing that has just jammed,
/// the integral makes the walls' loop with the soft packing under-damped, and measured holds got
/// worse (doc/styles/fix/servo_wall.md).
inline constexpr double biaxial_integral = 0.1;

/// The largest integral gain stable with the grains held still for every contact damping:
/// g (2 + b) < 2 (Jury's criterion of the loop, doc/styles/fix/servo_wall.md).
inline double integral_bound(double gain) {
    return 2.0 / gain - 2.0;
}

struct ServoController {
    double gain = 0.5; ///< fraction of the overlap error removed per step (0 < g <= 1)
    double vmax = 0.0; ///< largest speed of a wall approaching the grains [m/s] (> 0)
    /// A wall already carrying half its target or more is not impacting loose grains: its speed
    /// limit is loaded_factor vmax, so that it follows a rearranging packing.
    double loaded_factor = 10.0;
    /// Integral gain b (0: none). The integral acts on the SIZE of the box, never on a wall
    /// alone: for two opposite walls driven together it grows by b g (a_lo + a_hi) / 2 per step
    /// and moves both walls outward alike, so that the rigid translation of the pair with the
    /// packing (a free mode: no contact is strained) stays purely proportional, i.e. damped. A
    /// wall driven without its opposite (which then stands still) has an integral of its own.
    /// a = error / (K dt + C); the integral is capped at +-vmax, learns only while the walls are
    /// loaded and their proportional parts within the speed limit (anti-windup: an approaching
    /// wall would arrive with an integral that drives it on into the packing), and is reset when
    /// a wall has no contact. A steadily moving wall then carries no steady error. Stable, grains
    /// held still, for g (2 + b) < 2.
    double integral_fraction = 0.0;
    std::array<double, 4> integral{}; ///< integral part of each wall's outward speed [m/s]

    /// Velocity along the axis (what Wall::velocity holds) for an outward speed.
    static double axis_velocity(int side, double outward) {
        return (side == xlo || side == ylo) ? -outward : outward;
    }

    /// Sets the velocities for the next step of the walls `sides` (each at most once), for the
    /// target stress S [N/m].
    void drive(Box& box, std::span<const int> sides, double target, double dt) {
        std::array<bool, 4> driven{}, touching{}, learning{};
        std::array<double, 4> a{}, cap{};
        for (int side : sides) {
            const std::size_t s = static_cast<std::size_t>(side);
            const Wall& w = box.wall[side];
            driven[s] = true;
            touching[s] = w.stiffness_sum > 0.0 && w.contacts > 0;
            if (!touching[s]) continue;
            a[s] = (w.force - target * box.length(side)) / (w.stiffness_sum * dt + w.damping_sum);
            const bool loaded = w.force >= 0.5 * target * box.length(side);
            cap[s] = loaded ? loaded_factor * vmax : vmax;
            learning[s] = loaded && std::abs(gain * a[s]) < cap[s];
        }
        for (std::size_t lo : {std::size_t{xlo}, std::size_t{ylo}}) {
            const std::size_t hi = lo + 1;
            if (driven[lo] && driven[hi]) {
                if (!touching[lo] || !touching[hi]) {
                    integral[lo] = integral[hi] = 0.0;
                } else if (learning[lo] && learning[hi]) {
                    const double step = integral_fraction * gain * 0.5 * (a[lo] + a[hi]);
                    integral[lo] = integral[hi] = std::clamp(integral[lo] + step, -vmax, vmax);
                }
                continue;
            }
            for (std::size_t s : {lo, hi}) {
                if (!driven[s]) continue;
                if (!touching[s])
                    integral[s] = 0.0;
                else if (learning[s])
                    integral[s] =
                        std::clamp(integral[s] + integral_fraction * gain * a[s], -vmax, vmax);
            }
        }
        for (int side : sides) {
            const std::size_t s = static_cast<std::size_t>(side);
            const double outward = touching[s]
                                       ? std::clamp(gain * a[s] + integral[s], -cap[s], cap[s])
                                       : (target > 0.0 ? -vmax : 0.0);
            box.wall[side].velocity = axis_velocity(side, outward);
        }
    }
};

/// A target stress given as a number or as v_name (an equal-style variable evaluated each step).
struct StressTarget {
    double value = 0.0;
    std::string variable; ///< empty: constant

    bool is_variable() const { return !variable.empty(); }

    /// "v_name" or a number; `what` names the keyword in errors.
    static StressTarget parse(const std::string& word, const std::string& what) {
        StressTarget t;
        if (word.rfind("v_", 0) == 0) {
            t.variable = word.substr(2);
            if (t.variable.empty())
                throw InputError("Missing variable name after 'v_' for " + what);
        } else {
            t.value = parse_double(word, what);
        }
        return t;
    }
    /// Checks that the variable exists (at init).
    void check(const Simulation& sim, const std::string& style) const {
        if (!is_variable()) return;
        if (!sim.evaluator || !sim.evaluator->has_variable(variable))
            throw InputError("Variable name '" + variable + "' for fix " + style +
                             " does not exist");
    }
    /// The target now [N/m].
    double now(Simulation& sim) {
        if (is_variable()) value = sim.evaluator->variable_value(variable);
        return value;
    }
};

/// Mean grain mass [kg/m] and mean bounding diameter [m] of the scene.
struct GrainScales {
    double mass = 0.0, diameter = 0.0;
};
inline GrainScales grain_scales(const Simulation& sim) {
    GrainScales s;
    const Grains& g = sim.grains;
    const std::size_t n = g.count();
    if (n == 0) return s;
    for (std::size_t i = 0; i < n; ++i) {
        s.mass += g.mass[i];
        s.diameter += 2.0 * g.size[i] * sim.shapes[g.shape[i]].bounding_radius;
    }
    s.mass /= static_cast<double>(n);
    s.diameter /= static_cast<double>(n);
    return s;
}

/// The default vmax (see the header): 1e-4 <d> sqrt(k_n / <m>); 0 without grains or pair style.
/// With a target stress S > 0, at most sqrt(1000) 1e-4 <d> sqrt(S / <m>): the same speed at
/// kappa = k_n / S = 1000, and an approach whose inertial number does not grow with kappa.
inline double default_wall_speed(const Simulation& sim, double target = 0.0) {
    const GrainScales s = grain_scales(sim);
    if (!sim.pair || s.mass <= 0.0) return 0.0;
    const double by_stiffness =
        1e-4 * s.diameter * std::sqrt(sim.pair->normal_stiffness() / s.mass);
    if (!(target > 0.0)) return by_stiffness;
    return std::min(by_stiffness,
                    std::sqrt(1000.0) * 1e-4 * s.diameter * std::sqrt(target / s.mass));
}

} // namespace granula
