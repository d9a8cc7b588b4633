// fix ID group damping local A | viscous G   (one or both, e.g. damping local 0.7 viscous 5)
//
// Numerical damping for reaching static states faster; off unless a deck asks for it.
// - local A (Cundall's non-viscous local damping, PFC): each component of the unbalanced force,
//   and the torque, loses the fraction A of its magnitude against the velocity component:
//       F_k -= A |F_k| sign(v_k)  (k = x, y),     T -= A |T| sign(omega),     0 <= A < 1
//   It acts only on accelerating grains and does not depend on the velocity's magnitude.
// - viscous G (global viscous damping, G in 1/s): F -= G m v, T -= G I omega. A free grain's
//   velocity decays as exp(-G t), its kinetic energy as exp(-2 G t).
// Applied in post_force, to the forces present then: define it after the fixes that add forces
// (gravity), so that their forces are damped too.
// Output: f_ID[1] = A, f_ID[2] = G.
#include "run/Simulation.h"

#include <cmath>

namespace granula {

class DampingFix : public Fix {
public:
    DampingFix(Simulation& sim, const std::string& id, const std::string& group, const Args& args)
        : Fix(sim, id, group), bit_(sim.groups.bit(group)) {
        require_args(args, 2, "fix ID group damping local A | viscous G");
        for (std::size_t k = 0; k < args.size(); k += 2) {
            if (k + 1 >= args.size()) throw InputError("Missing value after '" + args[k] + "'");
            if (args[k] == "local") {
                local_ = parse_double(args[k + 1], "damping local");
                if (!(local_ >= 0.0 && local_ < 1.0))
                    throw InputError("fix damping: local A must lie in [0, 1), got '" +
                                     args[k + 1] + "'");
            } else if (args[k] == "viscous") {
                viscous_ = parse_double(args[k + 1], "damping viscous");
                if (!(viscous_ >= 0.0))
                    throw InputError("fix damping: viscous G must be >= 0, got '" + args[k + 1] +
                                     "'");
            } else {
                unknown_keyword(args[k], "fix damping", "local viscous");
            }
        }
    }

    unsigned hooks() const override { return POST_FORCE; }

    void post_force() override {
        Grains& g = sim_.grains;
        const std::size_t n = g.count();
        const double a = local_, gv = viscous_;
        for (std::size_t i = 0; i < n; ++i) {
            if (!(g.mask[i] & bit_)) continue;
            Vec2& f = g.f[i];
            double& t = g.torque[i];
            const Vec2 v = g.v[i];
            const double w = g.omega[i];
            if (a > 0.0) {
                f.x -= a * std::abs(f.x) * sign(v.x);
                f.y -= a * std::abs(f.y) * sign(v.y);
                t -= a * std::abs(t) * sign(w);
            }
            if (gv > 0.0) {
                f -= (gv * g.mass[i]) * v;
                t -= gv * g.inertia[i] * w;
            }
        }
    }

    std::size_t vector_size() const override { return 2; }
    double vector(std::size_t i) override { return i == 0 ? local_ : viscous_; }

private:
    static double sign(double x) { return x > 0.0 ? 1.0 : (x < 0.0 ? -1.0 : 0.0); }
    std::uint32_t bit_;
    double local_ = 0.0, viscous_ = 0.0;
};

} // namespace granula

GRANULA_FIX("damping", granula::DampingFix);
