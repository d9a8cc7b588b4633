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
// damping, which responds to the wall's speed at once. The error after the step is then (1 - g)
// times the error before: it decays for 0 < g < 2 and without overshoot for g <= 1. Leaving C out
// (a gain from K alone) overshoots by the factor 1 + C / (K dt) = 1 + 2 zeta sqrt(m/k_n) / dt, ~7
// at zeta = 0.3, dt = 0.1 sqrt(m/k_n): the wall then chatters at +-vmax. Grains that yield make the
// effective stiffness smaller than K, which only lowers the factor. The wall lags the contact
// force, which acts on the grains touching it as a viscous force of coefficient (K dt + C) / g: it
// removes energy, never adds it.
//
// Default maximum speed (default_wall_speed): vmax = 1e-4 <d> sqrt(k_n / <m>), i.e. 1e-4 mean
// diameters per contact time sqrt(<m>/k_n). A grain hit at that speed takes a contact force
// k_n h ~ vmax sqrt(<m> k_n) = 1e-4 k_n <d>, a tenth of the mean contact force S <d> of the study
// (S = sigma0 = k_n / 1000): wall impacts stay small compared to the load being applied.
//
// Units (2D, per unit thickness): S and F/L in N/m, F in N/m, k_n and K in N/m, C in N s/m,
// dt in s, u and vmax in m/s.
#include "core/Error.h"
#include "grains/Walls.h"
#include "run/Simulation.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

namespace granula {

struct ServoController {
    double gain = 0.5; ///< fraction of the overlap error removed per step (0 < g <= 1)
    double vmax = 0.0; ///< largest speed of a wall approaching the grains [m/s] (> 0)
    /// A wall already carrying half its target or more is not impacting loose grains: its speed
    /// limit is loaded_factor vmax, so that it follows a rearranging packing.
    double loaded_factor = 10.0;
    /// Integral gain b (0: none; fix biaxial 0.1): the integral part of each wall's speed grows
    /// by b g a per step, a = error / (K dt + C), capped at +-vmax; reset when the wall has no
    /// contact. On a still packing the error then obeys e' = (1 - g) e - I, I' = I + b g e: the
    /// eigenvalues stay real and inside the unit circle for b g <= g^2 / 4 (b <= 0.125 at g = 0.5);
    /// a wall moving at a steady speed u then carries no steady error.
    double integral_fraction = 0.0;
    std::array<double, 4> integral{}; ///< integral part of each wall's outward speed [m/s]

    /// Outward speed of one wall (positive: away from the grains) for target stress S [N/m].
    double outward_speed(const Box& box, int side, double target, double dt) {
        const Wall& w = box.wall[side];
        double& ui = integral[static_cast<std::size_t>(side)];
        if (w.stiffness_sum <= 0.0 || w.contacts == 0) {
            ui = 0.0;
            return target > 0.0 ? -vmax : 0.0;
        }
        const double error = w.force - target * box.length(side);
        const double a = error / (w.stiffness_sum * dt + w.damping_sum);
        ui = std::clamp(ui + integral_fraction * gain * a, -vmax, vmax);
        const double u = gain * a + ui;
        const double cap = w.force >= 0.5 * target * box.length(side) ? loaded_factor * vmax : vmax;
        return std::clamp(u, -cap, cap);
    }

    /// Velocity along the axis (what Wall::velocity holds) for an outward speed.
    static double axis_velocity(int side, double outward) {
        return (side == xlo || side == ylo) ? -outward : outward;
    }

    /// Sets the wall's velocity for the next step.
    void drive(Box& box, int side, double target, double dt) {
        box.wall[side].velocity = axis_velocity(side, outward_speed(box, side, target, dt));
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
inline double default_wall_speed(const Simulation& sim) {
    const GrainScales s = grain_scales(sim);
    if (!sim.pair || s.mass <= 0.0) return 0.0;
    return 1e-4 * s.diameter * std::sqrt(sim.pair->normal_stiffness() / s.mass);
}

} // namespace granula
