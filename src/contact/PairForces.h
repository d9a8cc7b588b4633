#pragma once
// What every pair style does with a contact point once it has found it: the per-pair friction
// coefficient and the accumulation of the point's force onto both grains.
#include "core/Vec2.h"
#include "grains/Grains.h"

#include <algorithm>

namespace granula {

/// Accumulates the force F (on j, at world point x) on grains i and j: force and torque.
inline void apply_pair_force(Grains& g, int i, int j, Vec2 x, Vec2 F) {
    g.f[i] -= F;
    g.f[j] += F;
    g.torque[i] -= cross(x - g.x[i], F);
    g.torque[j] += cross(x - g.x[j], F);
}

/// Friction of the pair: the law's mu, or the smaller of the grains' own (`set mu`) when any grain
/// has one (`override_on`); a grain without its own (mu < 0) takes the law's.
/// grain_mu: the grains' own coefficients (Grains::mu's data).
inline double pair_friction(const double* grain_mu, int i, int j, double mu, bool override_on) {
    if (!override_on) return mu;
    const double mi = grain_mu[i] >= 0 ? grain_mu[i] : mu;
    const double mj = grain_mu[j] >= 0 ? grain_mu[j] : mu;
    return std::min(mi, mj);
}
inline double pair_friction(const Grains& g, int i, int j, double mu, bool override_on) {
    return pair_friction(g.mu.data(), i, j, mu, override_on);
}

} // namespace granula
