// compute ID group contacts [points compressive|all]
//
// Counts of the study's contact types (doc/model/observables.md; Szarf et al. 2011, Fig. 3 and
// sec. 5.1) over the NEIGHBOUR contacts between two grains of the group (pairs of grains with at
// least one selected point; walls excluded), classified by styles/compute/contact_pairs.h:
//   polygons  CE (corner-edge, one point)  EE (edge-edge, two points)
//   clumps    (i) one disc pair  (ii) two points, three discs  (iii) two points, four discs
//             (iv) three points or more
//   groups    CE = (i) + (ii) + polygon CE,  EE = (iii) + (iv) + polygon EE
//             SC (simple: one point)  CC (complex: several points)
// N* (the number of neighbour contacts) gives omega* = N*_b / N*_a between two states, and with
// the SC / CC counts lambda = omega* N_a / N_b (the study's normalisation).
//
// Output: scalar N*; vector
//   [1] N*  [2] contact points of those pairs
//   [3] (i)  [4] (ii)  [5] (iii)  [6] (iv)  [7] polygon CE  [8] polygon EE
//   [9] CE group  [10] EE group  [11] SC  [12] CC
//   [13]-[22] the fractions [3]-[12] / N* (0 when N* = 0)
// Cost: O(P log P) for P contact points (sorting them into pairs); needs the contact table.
#include "api/Style.h"
#include "run/Simulation.h"
#include "styles/compute/contact_pairs.h"

namespace granula {

class ContactsCompute : public Compute {
public:
    ContactsCompute(Simulation& sim, const std::string& id, const std::string& group,
                    const Args& args)
        : Compute(sim, id, group), bit_(sim.groups.bit(group)) {
        for (std::size_t k = 0; k < args.size(); k += 2) {
            const std::string& w = args[k];
            if (w != "points") unknown_keyword(w, "compute contacts", "points");
            if (k + 1 >= args.size())
                throw InputError("compute contacts: missing value after '" + w + "'");
            const std::string& v = args[k + 1];
            if (v == "compressive")
                selection_ = PointSelection::compressive;
            else if (v == "all")
                selection_ = PointSelection::all;
            else
                throw InputError("compute contacts: unknown points '" + v +
                                 "'. Valid choices are: compressive all");
        }
    }
    void init() override { bit_ = sim_.groups.bit(group_); }
    bool needs_contacts() const override { return true; }
    bool has_scalar() const override { return true; }
    std::size_t vector_size() const override { return 22; }

protected:
    double compute_scalar() override { return vector(1); }
    void compute_vector(std::vector<double>& out) override {
        require_current(sim_.contacts, sim_.step, "contacts", id_);
        pairs_.build(sim_.contacts, sim_.grains, sim_.shapes, bit_, selection_, false);
        out.assign(22, 0.0);
        for (const NeighbourContact& c : pairs_.pairs) {
            out[0] += 1;
            out[1] += c.points;
            out[2 + static_cast<int>(c.kind)] += 1;
            out[c.ce_group() ? 8 : 9] += 1;
            out[c.simple() ? 10 : 11] += 1;
        }
        if (out[0] > 0)
            for (int k = 0; k < 10; ++k) out[12 + k] = out[2 + k] / out[0];
    }

private:
    std::uint32_t bit_;
    PointSelection selection_ = PointSelection::compressive;
    NeighbourContacts pairs_;
};

} // namespace granula

GRANULA_COMPUTE("contacts", granula::ContactsCompute);
