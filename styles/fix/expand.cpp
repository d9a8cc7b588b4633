// fix ID group expand rate R target S [every N]
//
// Grain expansion (step 2 of the study's protocol): every N steps the size of every grain of the
// group is multiplied by (1 + R N dt), shapes kept, so sizes grow at the relative rate R [1/s]:
//     s <- s (1 + R N dt),   m = rho A s^2,   I = rho J s^4   (A, J of the unit shape)
// The grains keep their centres and velocities. Growth stops for good once the mean stress of the
// existing walls, (1/n) sum_w F_w / L_w [N/m], reaches the target S [N/m]: the fix prints that it
// stopped and ends the run (as fix halt's `error continue`).
// Quasi-static when the relative growth per step is small against the relative overlap at the
// target, R dt << S / k_n (doc/styles/fix/expand.md derives it; e.g. R dt = 0.05 S / k_n).
// Output: f_ID = the cumulative size factor; f_ID[1] size factor, [2] mean wall stress [N/m],
// [3] 1 once the target was reached, else 0.
#include "core/Binary.h"
#include "run/Simulation.h"

#include <fmt/format.h>

namespace granula {

class ExpandFix : public Fix {
public:
    ExpandFix(Simulation& sim, const std::string& id, const std::string& group, const Args& args)
        : Fix(sim, id, group), bit_(sim.groups.bit(group)) {
        const char* usage = "fix ID group expand rate R target S [every N]";
        require_args(args, 4, usage);
        bool has_rate = false, has_target = false;
        for (std::size_t k = 0; k < args.size(); k += 2) {
            if (k + 1 >= args.size()) throw InputError("Missing value after '" + args[k] + "'");
            if (args[k] == "rate") {
                rate_ = parse_double(args[k + 1], "expand rate");
                has_rate = true;
            } else if (args[k] == "target") {
                target_ = parse_double(args[k + 1], "expand target");
                has_target = true;
            } else if (args[k] == "every") {
                every_ = parse_int(args[k + 1], "expand every");
                if (every_ < 1) throw InputError("fix expand: every must be >= 1");
            } else {
                unknown_keyword(args[k], "fix expand", "rate target every");
            }
        }
        if (!has_rate || !has_target)
            throw InputError(std::string("fix expand needs both 'rate R' and 'target S': ") +
                             usage);
        if (!(rate_ > 0.0)) throw InputError("fix expand: rate must be positive");
        if (!(target_ > 0.0)) throw InputError("fix expand: target must be positive");
    }

    unsigned hooks() const override { return END_OF_STEP; }

    void init() override {
        if (!sim_.box.defined) throw InputError("fix expand needs a box (create_box)");
        walls_ = 0;
        for (const auto& w : sim_.box.wall) walls_ += w.exists ? 1 : 0;
        if (walls_ == 0) throw InputError("fix expand needs walls: its target is a wall stress");
    }

    // Reaching the target ends the run on whatever step it happens (a thermo line follows).
    bool reads_output_on(long long /*step*/) const override { return !done_; }

    void end_of_step() override {
        if (done_) return;
        if (mean_wall_stress() >= target_) return stop();
        if (sim_.step % every_ != 0) return;
        const double f = 1.0 + rate_ * static_cast<double>(every_) * sim_.dt;
        factor_ *= f;
        Grains& g = sim_.grains;
        const Shapes& shapes = sim_.shapes;
        auto& bound = sim_.neighbors.bounding_radius;
        const bool has_bound = bound.size() == g.count();
        for (std::size_t i = 0; i < g.count(); ++i) {
            if (!(g.mask[i] & bit_)) continue;
            const ShapeInfo& s = shapes[g.shape[i]];
            const double size = g.size[i] * f;
            g.size[i] = size;
            g.mass[i] = g.density[i] * s.area * size * size;
            g.inertia[i] = g.density[i] * s.polar_moment * size * size * size * size;
            // The pair styles recompute their radii from the sizes each step; the list's copy is
            // kept current for its readers, and the list rebuilds when growth eats half its skin.
            if (has_bound) bound[i] = size * s.bounding_radius;
        }
    }

    std::optional<double> scalar() override { return factor_; }
    std::size_t vector_size() const override { return 3; }
    double vector(std::size_t i) override {
        switch (i) {
        case 0:
            return factor_;
        case 1:
            return mean_wall_stress();
        case 2:
            return done_ ? 1.0 : 0.0;
        default:
            return 0.0;
        }
    }

    void write_state(BinaryWriter& w) const override {
        w.value(factor_);
        w.value(done_);
    }
    void read_state(BinaryReader& r) override {
        r.value(factor_);
        r.value(done_);
    }

private:
    double mean_wall_stress() const {
        const Box& b = sim_.box;
        double sum = 0.0;
        int n = 0;
        for (int s = 0; s < 4; ++s)
            if (b.wall[s].exists) {
                sum += b.stress(s);
                ++n;
            }
        return n ? sum / n : 0.0;
    }
    void stop() {
        done_ = true;
        sim_.out.both(fmt::format("fix expand {}: mean wall stress {:.6g} N/m reached the target "
                                  "{:.6g} N/m at step {}; sizes grown by {:.6g}; growth stopped\n",
                                  id_, mean_wall_stress(), target_, sim_.step, factor_));
        request_halt(
            fmt::format("fix {} expand reached the mean wall stress {:.6g} N/m", id_, target_));
    }

    std::uint32_t bit_;
    double rate_ = 0.0, target_ = 0.0;
    long long every_ = 1;
    double factor_ = 1.0;
    bool done_ = false;
    int walls_ = 0;
};

} // namespace granula

GRANULA_FIX("expand", granula::ExpandFix);
