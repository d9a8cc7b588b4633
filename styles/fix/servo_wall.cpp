// fix ID group servo/wall WALL... stress S [gain G] [integral B] [vmax V]
//
// Stress-controlled walls (step 3 of the study's protocol, and the lateral walls of a biaxial
// test). Each named wall (xlo xhi ylo yhi) moves along its normal so that its stress F / L (the
// normal force the grains push on it per unit length of wall, N/m) reaches and holds S:
//     u_out = g (F - S L) / (K dt + C),   |u_out| <= vmax (10 vmax once F >= S L / 2),
// K = sum of k_n and C = sum of the normal viscous coefficients over the wall's contacts
// (styles/fix/servo_controller.h: the wall removes per step the fraction g of its overlap error,
// stable for 0 < g < 2, monotone for g <= 1). A wall without contacts moves toward the grains at
// vmax. The fix sets the walls' velocities; the run loop moves them. When the fix is deleted its
// walls stop.
//
// S: a number [N/m] or v_name, an equal-style variable evaluated every step (ramps).
// gain G: fraction of the overlap error per step, 0 < G <= 1 (default 0.5).
// integral B: integral gain on the box size (default 0), stable for G (2 + B) < 2.
// vmax V [m/s]: default min(1e-4 <d> sqrt(k_n / <m>), sqrt(1000) 1e-4 <d> sqrt(S / <m>)) with S
// the target at the run's start (see servo_controller.h).
// Output: f_ID = the target S now; f_ID[k] = stress of the k-th wall named [N/m].
#include "core/Binary.h"
#include "run/Simulation.h"
#include "styles/fix/servo_controller.h"

#include <algorithm>
#include <fmt/format.h>
#include <vector>

namespace granula {

class ServoWallFix : public Fix {
public:
    ServoWallFix(Simulation& sim, const std::string& id, const std::string& group, const Args& args)
        : Fix(sim, id, group) {
        const char* usage =
            "fix ID group servo/wall WALL... stress S [gain G] [integral B] [vmax V]";
        require_args(args, 3, usage);
        std::size_t k = 0;
        for (; k < args.size() && args[k] != "stress"; ++k) {
            const int side = Box::side_from_name(args[k]);
            if (side < 0)
                throw InputError("fix servo/wall: unknown wall '" + args[k] +
                                 "'. Valid walls are: xlo xhi ylo yhi (then 'stress S')");
            for (int s : sides_)
                if (s == side)
                    throw InputError("fix servo/wall: wall '" + args[k] + "' named twice");
            sides_.push_back(side);
        }
        if (sides_.empty()) throw InputError(std::string("fix servo/wall needs walls: ") + usage);
        if (k + 1 >= args.size())
            throw InputError(std::string("fix servo/wall needs 'stress S': ") + usage);
        target_ = StressTarget::parse(args[k + 1], "fix servo/wall stress");
        for (k += 2; k < args.size(); k += 2) {
            if (k + 1 >= args.size()) throw InputError("Missing value after '" + args[k] + "'");
            if (args[k] == "gain")
                controller_.gain = parse_double(args[k + 1], "servo/wall gain");
            else if (args[k] == "integral") {
                controller_.integral_fraction = parse_double(args[k + 1], "servo/wall integral");
                if (!(controller_.integral_fraction >= 0.0))
                    throw InputError("fix servo/wall: integral must be >= 0, got '" + args[k + 1] +
                                     "'");
            } else if (args[k] == "vmax") {
                vmax_given_ = parse_double(args[k + 1], "servo/wall vmax");
                if (!(vmax_given_ > 0.0))
                    throw InputError("fix servo/wall: vmax must be positive, got '" + args[k + 1] +
                                     "'");
            } else
                unknown_keyword(args[k], "fix servo/wall", "gain integral vmax");
        }
        if (!(controller_.gain > 0.0 && controller_.gain <= 1.0))
            throw InputError("fix servo/wall: gain must lie in (0, 1], got " +
                             std::to_string(controller_.gain));
        const double bound = integral_bound(controller_.gain);
        if (controller_.integral_fraction > 0.0 && controller_.integral_fraction >= bound)
            throw InputError(fmt::format("fix servo/wall: integral {} with gain {} is unstable: "
                                         "it needs gain (2 + integral) < 2, i.e. integral < {}",
                                         controller_.integral_fraction, controller_.gain, bound));
    }
    ~ServoWallFix() override {
        for (int s : sides_) sim_.box.wall[s].velocity = 0.0;
    }

    unsigned hooks() const override { return POST_FORCE; }

    void init() override {
        if (!sim_.box.defined) throw InputError("fix servo/wall needs a box (create_box)");
        for (int s : sides_)
            if (!sim_.box.wall[s].exists)
                throw InputError(std::string("fix servo/wall: wall '") + Box::name(s) +
                                 "' does not exist (create_box ... walls)");
        target_.check(sim_, "servo/wall");
        // The first run after read_restart keeps the saved speed limit: the default one depends
        // on the grains' masses, which fix expand may have changed since (bit-identical restart).
        controller_.vmax = restored_vmax_ > 0.0 ? restored_vmax_
                           : vmax_given_ > 0.0
                               ? vmax_given_
                               : default_wall_speed(sim_, std::abs(target_.now(sim_)));
        restored_vmax_ = -1.0;
        if (!(controller_.vmax > 0.0))
            throw InputError("fix servo/wall: cannot derive a default vmax (no grains or no "
                             "pair style): give 'vmax V'");
    }

    // A stress given as a variable is evaluated after the forces of every step.
    bool reads_output_on(long long /*step*/) const override { return target_.is_variable(); }

    // The wall forces of this step are complete: set the velocities the walls move with next.
    void post_force() override {
        const double s = target_.now(sim_);
        controller_.drive(sim_.box, sides_, s, sim_.dt);
    }

    std::optional<double> scalar() override { return target_.value; }
    std::size_t vector_size() const override { return sides_.size(); }
    double vector(std::size_t i) override {
        return i < sides_.size() ? sim_.box.stress(sides_[i]) : 0.0;
    }

    void write_state(BinaryWriter& w) const override {
        w.value(target_.value);
        w.value(controller_.vmax);
        for (double u : controller_.integral) w.value(u);
    }
    void read_state(BinaryReader& r) override {
        r.value(target_.value);
        r.value(controller_.vmax);
        for (double& u : controller_.integral) r.value(u);
        restored_vmax_ = controller_.vmax;
    }

private:
    std::vector<int> sides_;
    StressTarget target_;
    ServoController controller_;
    double vmax_given_ = -1.0;    ///< -1: the default
    double restored_vmax_ = -1.0; ///< from a restart file, used by the next init only
};

} // namespace granula

GRANULA_FIX("servo/wall", granula::ServoWallFix);
