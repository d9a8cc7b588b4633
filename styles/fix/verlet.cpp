// fix ID group verlet: velocity Verlet for translation and rotation (LAMMPS's nve/sphere in 2D).
//   v += a dt/2; x += v dt   (initial_integrate)
//   v += a dt/2              (final_integrate, with the new forces)
// Symplectic, second order; contact damping sees the half-step velocity.
#include "run/Simulation.h"
#include "styles/fix/integrators.h"

namespace granula {

class VerletFix : public IntegratorFix {
public:
    VerletFix(Simulation& sim, const std::string& id, const std::string& group, const Args& args)
        : IntegratorFix(sim, id, group, args, "verlet") {}
    unsigned hooks() const override { return INITIAL_INTEGRATE | FINAL_INTEGRATE; }

    void initial_integrate() override {
        Grains& g = sim_.grains;
        const double dt = sim_.dt, half = 0.5 * sim_.dt;
        for (int i : rows_) {
            g.v[i] += (half / g.mass[i]) * g.f[i];
            g.omega[i] += half * g.torque[i] / g.inertia[i];
            g.x[i] += dt * g.v[i];
            g.theta[i] += dt * g.omega[i];
        }
    }
    void final_integrate() override {
        Grains& g = sim_.grains;
        const double half = 0.5 * sim_.dt;
        for (int i : rows_) {
            g.v[i] += (half / g.mass[i]) * g.f[i];
            g.omega[i] += half * g.torque[i] / g.inertia[i];
        }
    }
};

} // namespace granula

GRANULA_FIX("verlet", granula::VerletFix);
