// compute ID group orientation N [file template] [count points|pairs] [points compressive|all]
//
// The fabric of the study (doc/model/observables.md; Szarf et al. 2011, sec. 5.2): a histogram of
// contact normal directions theta = atan2(n_y, n_x) folded into [0, pi) (a normal and its
// opposite are the same contact direction), in N equal bins, for every contact between grains of
// the group (walls excluded) and per contact group: CE, EE, SC, CC
// (styles/compute/contact_pairs.h). `count points` (default) counts each contact point with its own
// normal; `count pairs` counts each neighbour contact once, along the sum of its points' normals.
// The study's P(theta) = N_b(theta) / N_a(theta) between two states is the ratio of two histograms:
// tools/orientation_ratio.py computes and plots it from two files.
//
// File: with `file template`, each evaluation on a new step writes the histogram to the template
// with '*' replaced by the step (atomically), e.g. `file orient.*.txt`:
//   # compute orientation ID step S: N bins over [0, 180) degrees, count points
//   # bin theta_lo theta_hi all CE EE SC CC
//   1 0 22.5 12 8 4 9 3
// The compute is evaluated by what uses it: thermo (`c_ID`), fix ave/time, a variable.
//
// Output: scalar = contacts counted; vector of 5N: bins of all [1..N], CE [N+1..2N],
// EE [2N+1..3N], SC [3N+1..4N], CC [4N+1..5N].
// Cost: O(P log P) per evaluation for P contact points; needs the contact table.
#include "api/Style.h"
#include "output/AtomicFile.h"
#include "run/Simulation.h"
#include "styles/compute/contact_pairs.h"

#include <fmt/format.h>

#include <cmath>
#include <numbers>

namespace granula {

class OrientationCompute : public Compute {
public:
    OrientationCompute(Simulation& sim, const std::string& id, const std::string& group,
                       const Args& args)
        : Compute(sim, id, group), bit_(sim.groups.bit(group)) {
        const std::string usage =
            "compute ID group orientation N [file template] [count points|pairs] "
            "[points compressive|all]";
        require_args(args, 1, usage);
        const long long n = parse_int(args[0], "compute orientation N (number of bins)");
        if (n < 1 || n > 100000)
            throw InputError("compute orientation: N must be between 1 and 100000, got " + args[0]);
        bins_ = static_cast<std::size_t>(n);
        for (std::size_t k = 1; k < args.size(); k += 2) {
            const std::string& w = args[k];
            if (w != "file" && w != "count" && w != "points")
                unknown_keyword(w, "compute orientation", "file count points");
            if (k + 1 >= args.size())
                throw InputError("compute orientation: missing value after '" + w + "'");
            const std::string& v = args[k + 1];
            if (w == "file") {
                if (v.find('*') == std::string::npos)
                    throw InputError("compute orientation: file template '" + v +
                                     "' needs a '*' (replaced by the step)");
                file_ = v;
            } else if (w == "count") {
                if (v != "points" && v != "pairs")
                    throw InputError("compute orientation: unknown count '" + v +
                                     "'. Valid choices are: points pairs");
                per_pair_ = v == "pairs";
            } else if (v == "compressive") {
                selection_ = PointSelection::compressive;
            } else if (v == "all") {
                selection_ = PointSelection::all;
            } else {
                throw InputError("compute orientation: unknown points '" + v +
                                 "'. Valid choices are: compressive all");
            }
        }
    }
    void init() override { bit_ = sim_.groups.bit(group_); }
    bool needs_contacts() const override { return true; }
    bool has_scalar() const override { return true; }
    std::size_t vector_size() const override { return 5 * bins_; }

protected:
    double compute_scalar() override {
        const auto& v = vector_values();
        double total = 0.0;
        for (std::size_t b = 0; b < bins_; ++b) total += v[b];
        return total;
    }
    void compute_vector(std::vector<double>& out) override {
        require_current(sim_.contacts, sim_.step, "orientation", id_);
        pairs_.build(sim_.contacts, sim_.grains, sim_.shapes, bit_, selection_, false);
        out.assign(5 * bins_, 0.0);
        const auto& pts = sim_.contacts.points;
        for (const NeighbourContact& c : pairs_.pairs) {
            const int* rows = pairs_.rows(c);
            auto add = [&](Vec2 n) {
                const std::size_t b = bin(n);
                out[b] += 1;
                out[(c.ce_group() ? 1 : 2) * bins_ + b] += 1;
                out[(c.simple() ? 3 : 4) * bins_ + b] += 1;
            };
            if (per_pair_) {
                Vec2 sum;
                for (int k = 0; k < c.points; ++k) sum += pts[rows[k]].n;
                add(sum);
            } else {
                for (int k = 0; k < c.points; ++k) add(pts[rows[k]].n);
            }
        }
        if (!file_.empty() && written_ != sim_.step) {
            write(out);
            written_ = sim_.step;
        }
    }

private:
    std::size_t bin(Vec2 n) const {
        double theta = std::atan2(n.y, n.x);
        if (theta < 0) theta += std::numbers::pi;
        const double width = std::numbers::pi / static_cast<double>(bins_);
        const auto b = static_cast<std::size_t>(theta / width);
        return b < bins_ ? b : bins_ - 1; // theta = pi after rounding folds onto the last bin
    }

    void write(const std::vector<double>& h) const {
        std::string name = file_;
        name.replace(name.find('*'), 1, std::to_string(sim_.step));
        std::string text = fmt::format(
            "# compute orientation {} step {}: {} bins over [0, 180) degrees, count {}\n"
            "# bin theta_lo theta_hi all CE EE SC CC\n",
            id_, sim_.step, bins_, per_pair_ ? "pairs" : "points");
        const double width = 180.0 / static_cast<double>(bins_);
        for (std::size_t b = 0; b < bins_; ++b)
            text += fmt::format("{} {:g} {:g} {:g} {:g} {:g} {:g} {:g}\n", b + 1,
                                width * static_cast<double>(b), width * static_cast<double>(b + 1),
                                h[b], h[bins_ + b], h[2 * bins_ + b], h[3 * bins_ + b],
                                h[4 * bins_ + b]);
        write_file_atomically(name, text);
    }

    std::uint32_t bit_;
    std::size_t bins_ = 1;
    std::string file_;
    bool per_pair_ = false;
    PointSelection selection_ = PointSelection::compressive;
    NeighbourContacts pairs_;
    long long written_ = -1;
};

} // namespace granula

GRANULA_COMPUTE("orientation", granula::OrientationCompute);
