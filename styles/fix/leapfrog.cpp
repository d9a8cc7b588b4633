// fix ID group leapfrog: PFC2D's central-difference scheme for translation and rotation.
//   x(t) = x(t - dt) + v(t - dt/2) dt                 (initial_integrate)
//   forces at x(t), contact damping with the lagged velocity v(t - dt/2), as in PFC
//   v(t + dt/2) = v(t - dt/2) + a(t) dt               (final_integrate)
// Positions stay in step with the clock and the walls; the stored velocities are the half-step
// ones, v(t + dt/2) after step t. The deck's velocities are v(0): the first run starts with a half
// kick v(dt/2) = v(0) + a(0) dt/2 from the setup forces (grains added later get theirs too).
// The positions are those of velocity Verlet; only the velocities reported differ by a half kick.
#include "core/Binary.h"
#include "run/Simulation.h"
#include "styles/fix/integrators.h"

namespace granula {

class LeapfrogFix : public IntegratorFix {
public:
    LeapfrogFix(Simulation& sim, const std::string& id, const std::string& group, const Args& args)
        : IntegratorFix(sim, id, group, args, "leapfrog") {}
    unsigned hooks() const override { return INITIAL_INTEGRATE | FINAL_INTEGRATE; }

    void init() override {
        IntegratorFix::init();
        started_.resize(sim_.grains.count(), 0);
    }
    void setup() override { // the half kick of grains not yet started
        Grains& g = sim_.grains;
        const double half = 0.5 * sim_.dt;
        for_each_row([&](int i) {
            if (started_[i]) return; // from the lambda: next row
            g.v[i] += (half / g.mass[i]) * g.f[i];
            g.omega[i] += half * g.torque[i] / g.inertia[i];
            started_[i] = 1;
        });
    }
    void initial_integrate() override {
        Grains& g = sim_.grains;
        const double dt = sim_.dt;
        for_each_row([&](int i) {
            g.x[i] += dt * g.v[i];
            g.theta[i] += dt * g.omega[i];
        });
    }
    void final_integrate() override {
        Grains& g = sim_.grains;
        const double dt = sim_.dt;
        for_each_row([&](int i) {
            g.v[i] += (dt / g.mass[i]) * g.f[i];
            g.omega[i] += dt * g.torque[i] / g.inertia[i];
        });
    }
    void write_state(BinaryWriter& w) const override { w.vector(started_); }
    void read_state(BinaryReader& r) override { r.vector(started_); }

private:
    std::vector<char> started_; ///< per grain row: the half kick was done
};

} // namespace granula

GRANULA_FIX("leapfrog", granula::LeapfrogFix);
