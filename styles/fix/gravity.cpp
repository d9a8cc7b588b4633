// fix ID group gravity G vector X Y [Z]
// A uniform acceleration of magnitude G [m/s^2] along (X, Y) on every grain of the group (LAMMPS's
// fix gravity, 2D; a Z component must be 0). Added in post_force.
#include "run/Simulation.h"

#include <cmath>

namespace granula {

class GravityFix : public Fix {
public:
    GravityFix(Simulation& sim, const std::string& id, const std::string& group, const Args& args)
        : Fix(sim, id, group), bit_(sim.groups.bit(group)) {
        require_args(args, 4, "fix ID group gravity G vector X Y [Z]");
        const double g = parse_double(args[0], "gravity magnitude");
        if (args[1] != "vector")
            throw InputError("Unknown fix gravity style '" + args[1] +
                             "'. Valid styles are: vector");
        Vec2 d{parse_double(args[2], "gravity x"), parse_double(args[3], "gravity y")};
        if (args.size() > 4 && parse_double(args[4], "gravity z") != 0.0)
            throw InputError("fix gravity: the z component must be 0 in 2D");
        const double len = norm(d);
        if (!(len > 0)) throw InputError("fix gravity: the direction vector is zero");
        acceleration_ = (g / len) * d;
    }
    unsigned hooks() const override { return POST_FORCE; }
    void post_force() override {
        Grains& gr = sim_.grains;
        for (std::size_t i = 0; i < gr.count(); ++i)
            if (gr.mask[i] & bit_) gr.f[i] += gr.mass[i] * acceleration_;
    }
    std::size_t vector_size() const override { return 2; }
    double vector(std::size_t i) override { return i == 0 ? acceleration_.x : acceleration_.y; }

private:
    std::uint32_t bit_;
    Vec2 acceleration_;
};

} // namespace granula

GRANULA_FIX("gravity", granula::GravityFix);
