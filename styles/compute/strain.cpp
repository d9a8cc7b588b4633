// compute ID group strain        (the group is not used: the walls are global)
// compute_modify ID reference
//
// Strains of the sample from the wall positions (doc/model/observables.md), compression positive,
// since a reference state with height H0 = yhi - ylo and width W0 = xhi - xlo:
//     eps1 = (H0 - H) / H0   (vertical, axial)       eps3 = (W0 - W) / W0   (lateral)
//     eps_v = eps1 + eps3    (volumetric, > 0 in contraction; the study's 2D "volume")
// Engineering (not logarithmic) strains, as in the study's plots. The reference is the box when
// the compute is created; `compute_modify ID reference` takes the box of that moment (e.g. at the
// end of the isotropic compression, just before the biaxial run).
//
// Output: vector [1] eps1  [2] eps3  [3] eps_v  [4] H0 [m]  [5] W0 [m]; scalar eps1.
// Cost: O(1) per evaluation.
#include "api/Style.h"
#include "core/Binary.h"
#include "run/Simulation.h"

namespace granula {

class StrainCompute : public Compute {
public:
    StrainCompute(Simulation& sim, const std::string& id, const std::string& group,
                  const Args& args)
        : Compute(sim, id, group) {
        if (!args.empty()) unknown_keyword(args[0], "compute strain", "(none)");
        take_reference();
    }
    void init() override {
        if (!(h0_ > 0.0 && w0_ > 0.0)) take_reference();
    }
    bool has_scalar() const override { return true; }
    std::size_t vector_size() const override { return 5; }
    void modify(const Args& args) override {
        if (args.size() == 1 && args[0] == "reference") {
            take_reference();
            ++sim_.serial; // the cached results of this step describe the old reference
            return;
        }
        if (args.empty()) throw InputError("compute_modify " + id_ + ": missing keyword");
        unknown_keyword(args[0], "compute_modify (compute strain)", "reference");
    }
    void write_state(BinaryWriter& out) const override {
        out.value(h0_);
        out.value(w0_);
    }
    void read_state(BinaryReader& in) override {
        in.value(h0_);
        in.value(w0_);
    }

protected:
    double compute_scalar() override { return axial(); }
    void compute_vector(std::vector<double>& out) override {
        check();
        const double e1 = axial(), e3 = (w0_ - sim_.box.width()) / w0_;
        out = {e1, e3, e1 + e3, h0_, w0_};
    }

private:
    void take_reference() {
        if (!sim_.box.defined) return; // taken at the first run then
        h0_ = sim_.box.height();
        w0_ = sim_.box.width();
    }
    void check() const {
        if (!(h0_ > 0.0 && w0_ > 0.0))
            throw InputError("Compute strain '" + id_ +
                             "' has no reference box: define the box before using it");
    }
    double axial() const {
        check();
        return (h0_ - sim_.box.height()) / h0_;
    }
    double h0_ = 0.0, w0_ = 0.0;
};

} // namespace granula

GRANULA_COMPUTE("strain", granula::StrainCompute);
