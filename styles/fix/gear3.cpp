// fix ID group gear3: third-order Gear predictor-corrector (4 values r, v, a, da/dt), the scheme
// of the study's polygon code (Allen & Tildesley, Nordsieck form, c = 1/6, 5/6, 1, 1/3), for
// translation and rotation. The forces see the predicted position and velocity.
// Stable for omega dt < sqrt(2) undamped; slightly dissipative (doc/model/physics-checks.md,
// section 2).
#include "core/Binary.h"
#include "run/Simulation.h"
#include "styles/fix/integrators.h"

namespace granula {

class Gear3Fix : public IntegratorFix {
public:
    Gear3Fix(Simulation& sim, const std::string& id, const std::string& group, const Args& args)
        : IntegratorFix(sim, id, group, args, "gear3") {}
    unsigned hooks() const override { return INITIAL_INTEGRATE | FINAL_INTEGRATE; }

    void init() override {
        IntegratorFix::init();
        const std::size_t n = sim_.grains.count();
        if (a_.size() != n) { // new grains: their higher derivatives start from the forces
            a_.assign(n, {});
            b_.assign(n, {});
            alpha_.assign(n, 0.0);
            beta_.assign(n, 0.0);
            started_ = false;
        }
    }
    void setup() override {
        if (started_) return;
        const Grains& g = sim_.grains;
        for_each_row([&](int i) {
            a_[i] = (1.0 / g.mass[i]) * g.f[i];
            alpha_[i] = g.torque[i] / g.inertia[i];
        });
        started_ = true;
    }
    void initial_integrate() override { // predictor (Taylor series)
        Grains& g = sim_.grains;
        const double dt = sim_.dt, dt2 = dt * dt / 2, dt3 = dt * dt * dt / 6;
        for_each_row([&](int i) {
            g.x[i] += dt * g.v[i] + dt2 * a_[i] + dt3 * b_[i];
            g.v[i] += dt * a_[i] + dt2 * b_[i];
            a_[i] += dt * b_[i];
            g.theta[i] += dt * g.omega[i] + dt2 * alpha_[i] + dt3 * beta_[i];
            g.omega[i] += dt * alpha_[i] + dt2 * beta_[i];
            alpha_[i] += dt * beta_[i];
        });
    }
    void final_integrate() override { // corrector
        Grains& g = sim_.grains;
        const double dt = sim_.dt;
        const double c0 = dt * dt / 12.0, c1 = 5.0 * dt / 12.0, c3 = 1.0 / dt;
        for_each_row([&](int i) {
            const Vec2 da = (1.0 / g.mass[i]) * g.f[i] - a_[i];
            g.x[i] += c0 * da;
            g.v[i] += c1 * da;
            a_[i] += da;
            b_[i] += c3 * da;
            const double dal = g.torque[i] / g.inertia[i] - alpha_[i];
            g.theta[i] += c0 * dal;
            g.omega[i] += c1 * dal;
            alpha_[i] += dal;
            beta_[i] += c3 * dal;
        });
    }
    void write_state(BinaryWriter& w) const override {
        w.vector(a_);
        w.vector(b_);
        w.vector(alpha_);
        w.vector(beta_);
        w.value(started_);
    }
    void read_state(BinaryReader& r) override {
        r.vector(a_);
        r.vector(b_);
        r.vector(alpha_);
        r.vector(beta_);
        r.value(started_);
    }

private:
    std::vector<Vec2> a_, b_;
    std::vector<double> alpha_, beta_;
    bool started_ = false;
};

} // namespace granula

GRANULA_FIX("gear3", granula::Gear3Fix);
