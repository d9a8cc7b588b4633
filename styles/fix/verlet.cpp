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
        // Raw restrict pointers: the columns never alias, and saying so lets the loop vectorise.
        Vec2* __restrict x = g.x.data();
        Vec2* __restrict v = g.v.data();
        double* __restrict theta = g.theta.data();
        double* __restrict omega = g.omega.data();
        const Vec2* __restrict f = g.f.data();
        const double* __restrict torque = g.torque.data();
        const double* __restrict mass = g.mass.data();
        const double* __restrict inertia = g.inertia.data();
        for_each_row([&](int i) {
            v[i] += (half / mass[i]) * f[i];
            omega[i] += half * torque[i] / inertia[i];
            x[i] += dt * v[i];
            theta[i] += dt * omega[i];
        });
    }
    void final_integrate() override {
        Grains& g = sim_.grains;
        const double half = 0.5 * sim_.dt;
        Vec2* __restrict v = g.v.data();
        double* __restrict omega = g.omega.data();
        const Vec2* __restrict f = g.f.data();
        const double* __restrict torque = g.torque.data();
        const double* __restrict mass = g.mass.data();
        const double* __restrict inertia = g.inertia.data();
        for_each_row([&](int i) {
            v[i] += (half / mass[i]) * f[i];
            omega[i] += half * torque[i] / inertia[i];
        });
    }
};

} // namespace granula

GRANULA_FIX("verlet", granula::VerletFix);
