// compute ID group compacity
//
// The solid fraction of the study (doc/model/observables.md):
//     xi = (sum over grains g of the group of A_g) / A_box,     A_g = a_shape s_g^2,
// with a_shape the EXACT area of the grain's shape at unit scale from the shape table (a clump is
// the union of its discs, never the sum; a polygon its shoelace area) and s_g the grain's scale;
// A_box = (xhi - xlo)(yhi - ylo) is the area inside the four walls now. Grains never cross the
// walls, so no grain area lies outside it.
//
// Output: scalar xi; vector [1] xi  [2] solid area [m^2]  [3] box area [m^2].
// Cost: O(N) per evaluation, no contact table.
#include "api/Style.h"
#include "run/Simulation.h"

namespace granula {

class CompacityCompute : public Compute {
public:
    CompacityCompute(Simulation& sim, const std::string& id, const std::string& group,
                     const Args& args)
        : Compute(sim, id, group), bit_(sim.groups.bit(group)) {
        if (!args.empty()) unknown_keyword(args[0], "compute compacity", "(none)");
    }
    void init() override { bit_ = sim_.groups.bit(group_); }
    bool has_scalar() const override { return true; }
    std::size_t vector_size() const override { return 3; }

protected:
    double compute_scalar() override { return solid_area() / box_area(); }
    void compute_vector(std::vector<double>& out) override {
        const double solid = solid_area(), box = box_area();
        out = {solid / box, solid, box};
    }

private:
    double solid_area() const {
        const Grains& g = sim_.grains;
        double sum = 0.0;
        for (std::size_t r = 0; r < g.count(); ++r)
            if (g.mask[r] & bit_) sum += sim_.shapes[g.shape[r]].area * g.size[r] * g.size[r];
        return sum;
    }
    double box_area() const {
        if (!sim_.box.defined)
            throw InputError("Compute compacity '" + id_ + "' used before the box is defined");
        const double a = sim_.box.area();
        if (!(a > 0.0))
            throw RunError("Compute compacity '" + id_ + "': the walls enclose no area");
        return a;
    }
    std::uint32_t bit_;
};

} // namespace granula

GRANULA_COMPUTE("compacity", granula::CompacityCompute);
