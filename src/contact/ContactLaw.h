#pragma once
// The study's contact law (doc/model/contact-law.md), the same for every shape and for grain-wall
// contacts:
//   f_n = max(0, k_n h + g_n dh/dt),     g_n = 2 zeta sqrt(m_eff k_n)
//   f_t: incremental spring, xi += v_t dt, f_t = -k_t xi, capped by Coulomb |f_t| <= mu f_n
// The tangential spring is a scalar along t = perp(n): in 2D that is the spring "rotated with the
// contact frame". A contact law is a small value; pair styles differ only in how they find points.
#include "core/Vec2.h"

#include <cmath>

namespace granula {

struct ContactLaw {
    double kn = 0.0;   ///< normal stiffness [N/m per m of thickness]
    double kt = 0.0;   ///< tangential stiffness
    double mu = 0.0;   ///< Coulomb friction coefficient
    double zeta = 0.0; ///< normal damping as a fraction of the critical damping of the pair

    bool frictional() const { return mu > 0.0 && kt > 0.0; }
    double damping(double meff) const { return 2.0 * zeta * std::sqrt(meff * kn); }
};

struct ContactForce {
    double fn = 0.0, ft = 0.0;
    bool sliding = false;
};

/// Force on j at one contact point, from the point's rates. `h` overlap (> 0), `hdot` its rate
/// (-vrel.n), `vt` the tangential relative velocity (vrel.perp(n)), `gn` damping coefficient,
/// `xi` the tangential spring (updated in place; ignored when the law is frictionless).
/// Inlined by force: it runs for every contact point, and a call would put the caller's
/// registers on the stack.
[[gnu::always_inline]] inline ContactForce contact_force_from_rates(const ContactLaw& law, double h,
                                                                    double hdot, double vt,
                                                                    double gn, double& xi,
                                                                    double dt, bool frictional) {
    ContactForce out;
    out.fn = law.kn * h + gn * hdot;
    if (out.fn < 0.0) out.fn = 0.0;
    if (frictional) {
        xi += vt * dt;
        double ft = -law.kt * xi;
        const double cap = law.mu * out.fn;
        if (std::abs(ft) > cap) {
            ft = ft > 0 ? cap : -cap;
            xi = -ft / law.kt;
            out.sliding = true;
        }
        out.ft = ft;
    }
    return out;
}

/// Force on j at one contact point. `h` overlap (> 0), `vrel` velocity of j's material point
/// relative to i's, `n` unit normal from i to j, `gn` damping coefficient, `xi` the tangential
/// spring (updated in place; ignored when the law is frictionless).
[[gnu::always_inline]] inline ContactForce contact_force(const ContactLaw& law, double h, Vec2 n,
                                                         Vec2 vrel, double gn, double& xi,
                                                         double dt, bool frictional) {
    return contact_force_from_rates(law, h, -dot(vrel, n), frictional ? dot(vrel, perp(n)) : 0.0,
                                    gn, xi, dt, frictional);
}

} // namespace granula
