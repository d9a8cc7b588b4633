// fix ID group leapfrog: PFC2D's central-difference scheme for translation and rotation.
//   v(t + dt/2) = v(t - dt/2) + a(t) dt,   x(t + dt) = x(t) + v(t + dt/2) dt
// The forces at t see the lagged velocity v(t - dt/2) (contact damping included), as in PFC.
// Velocities given by the deck are taken as v(-dt/2).
#include "run/Simulation.h"
#include "styles/fix/integrators.h"

namespace granula {

class LeapfrogFix : public IntegratorFix {
public:
    LeapfrogFix(Simulation& sim, const std::string& id, const std::string& group, const Args& args) :
        IntegratorFix(sim, id, group, args, "leapfrog") {}
    unsigned hooks() const override { return FINAL_INTEGRATE; }

    void final_integrate() override {
        Grains& g = sim_.grains;
        const double dt = sim_.dt;
        for (int i : rows_) {
            g.v[i] += (dt / g.mass[i]) * g.f[i];
            g.omega[i] += dt * g.torque[i] / g.inertia[i];
            g.x[i] += dt * g.v[i];
            g.theta[i] += dt * g.omega[i];
        }
    }
};

} // namespace granula

GRANULA_FIX("leapfrog", granula::LeapfrogFix);
