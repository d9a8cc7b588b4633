// fix ID group biaxial rate EDOT | inertial I  sigma3 S [gain G] [vmax V]
//
// The study's biaxial test (step 4 of the protocol): the bottom and top walls (ylo, yhi) close at a
// constant engineering strain rate EDOT (compression positive), each moving inward at EDOT H0 / 2,
// while the lateral walls (xlo, xhi) are servoed to the constant stress sigma3 = S with the
// controller of fix servo/wall (styles/fix/servo_controller.h), plus its integral term
// (biaxial_integral, 0.1). The rate is given directly
// (`rate EDOT`, 1/s) or through the inertial number (`inertial I`):
//     I = EDOT sqrt(<m> / sigma3),   <m> the mean grain mass [kg/m]   (Roux's 2D form)
// evaluated when the fix is first initialised.
//
// Strains (engineering, from the walls, compression positive), from the box at the fix's creation
// (height H0, width W0):
//     eps1 = (H0 - H) / H0,   eps3 = (W0 - W) / W0,   eps_v = eps1 + eps3
// Stresses: sigma1 = mean stress of ylo and yhi, sigma3 = mean stress of xlo and xhi [N/m].
// Output: f_ID = eps1; f_ID[1..6] = eps1 eps3 eps_v sigma1 sigma3 EDOT.
// S: a number [N/m] or v_name; gain G (default 0.5), vmax V [m/s] of the lateral walls
// (default 1e-4 <d> sqrt(k_n / <m>)). Deleting the fix stops the four walls.
#include "core/Binary.h"
#include "run/Simulation.h"
#include "styles/fix/servo_controller.h"

#include <array>
#include <cmath>
#include <fmt/format.h>

namespace granula {

class BiaxialFix : public Fix {
public:
    BiaxialFix(Simulation& sim, const std::string& id, const std::string& group, const Args& args)
        : Fix(sim, id, group) {
        // The lateral walls move out steadily as the sample dilates: the integral term removes
        // the proportional law's steady lag (C / g) u / L (servo_controller.h).
        controller_.integral_fraction = biaxial_integral;
        const char* usage =
            "fix ID group biaxial rate EDOT | inertial I  sigma3 S [gain G] [vmax V]";
        require_args(args, 4, usage);
        if (args[0] == "rate") {
            edot_ = parse_double(args[1], "biaxial rate");
        } else if (args[0] == "inertial") {
            inertial_ = parse_double(args[1], "biaxial inertial number");
            if (!(inertial_ > 0.0)) throw InputError("fix biaxial: inertial I must be positive");
        } else {
            unknown_keyword(args[0], "fix biaxial", "rate inertial");
        }
        if (args[2] != "sigma3") unknown_keyword(args[2], "fix biaxial (after the rate)", "sigma3");
        target_ = StressTarget::parse(args[3], "fix biaxial sigma3");
        for (std::size_t k = 4; k < args.size(); k += 2) {
            if (k + 1 >= args.size()) throw InputError("Missing value after '" + args[k] + "'");
            if (args[k] == "gain") {
                controller_.gain = parse_double(args[k + 1], "biaxial gain");
                if (!(controller_.gain > 0.0 && controller_.gain <= 1.0))
                    throw InputError("fix biaxial: gain must lie in (0, 1], got '" + args[k + 1] +
                                     "'");
            } else if (args[k] == "vmax") {
                vmax_given_ = parse_double(args[k + 1], "biaxial vmax");
                if (!(vmax_given_ > 0.0))
                    throw InputError("fix biaxial: vmax must be positive, got '" + args[k + 1] +
                                     "'");
            } else {
                unknown_keyword(args[k], "fix biaxial", "gain vmax");
            }
        }
        const Box& box = sim.box;
        if (!box.defined) throw InputError("fix biaxial needs a box (create_box)");
        for (int s = 0; s < 4; ++s)
            if (!box.wall[s].exists)
                throw InputError(std::string("fix biaxial needs all four walls; '") + Box::name(s) +
                                 "' does not exist");
        h0_ = box.height();
        w0_ = box.width();
    }
    ~BiaxialFix() override {
        for (auto& w : sim_.box.wall) w.velocity = 0.0;
    }

    unsigned hooks() const override { return POST_FORCE; }

    void init() override {
        target_.check(sim_, "biaxial");
        if (inertial_ > 0.0 && !rate_set_) {
            const double s3 = std::abs(target_.now(sim_));
            const GrainScales g = grain_scales(sim_);
            if (!(s3 > 0.0) || !(g.mass > 0.0))
                throw InputError("fix biaxial inertial needs grains and sigma3 > 0");
            edot_ = inertial_ / std::sqrt(g.mass / s3);
            sim_.out.both(fmt::format("  fix biaxial {}: I = {:.4g}, <m> = {:.6g} kg/m, sigma3 = "
                                      "{:.6g} N/m: strain rate {:.6g} /s\n",
                                      id_, inertial_, g.mass, s3, edot_));
        }
        rate_set_ = true;
        // The first run after read_restart keeps the saved speed limit (see fix servo/wall).
        controller_.vmax = restored_vmax_ > 0.0 ? restored_vmax_
                           : vmax_given_ > 0.0  ? vmax_given_
                                                : default_wall_speed(sim_);
        restored_vmax_ = -1.0;
        if (!(controller_.vmax > 0.0))
            throw InputError("fix biaxial: cannot derive a default vmax: give 'vmax V'");
    }

    // A stress given as a variable is evaluated after the forces of every step.
    bool reads_output_on(long long /*step*/) const override { return target_.is_variable(); }

    void post_force() override {
        Box& box = sim_.box;
        const double v = 0.5 * edot_ * h0_;
        box.wall[ylo].velocity = v;
        box.wall[yhi].velocity = -v;
        const double s3 = target_.now(sim_);
        static constexpr std::array<int, 2> lateral{xlo, xhi};
        controller_.drive(box, lateral, s3, sim_.dt);
    }

    std::optional<double> scalar() override { return eps1(); }
    std::size_t vector_size() const override { return 6; }
    double vector(std::size_t i) override {
        const Box& b = sim_.box;
        switch (i) {
        case 0:
            return eps1();
        case 1:
            return eps3();
        case 2:
            return eps1() + eps3();
        case 3:
            return 0.5 * (b.stress(ylo) + b.stress(yhi));
        case 4:
            return 0.5 * (b.stress(xlo) + b.stress(xhi));
        case 5:
            return edot_; // 0 until the first run's init when given as `inertial`
        default:
            return 0.0;
        }
    }

    void write_state(BinaryWriter& w) const override {
        w.value(h0_);
        w.value(w0_);
        w.value(edot_);
        w.value(rate_set_);
        w.value(target_.value);
        w.value(controller_.vmax);
        for (double u : controller_.integral) w.value(u);
    }
    void read_state(BinaryReader& r) override {
        r.value(h0_);
        r.value(w0_);
        r.value(edot_);
        r.value(rate_set_);
        r.value(target_.value);
        r.value(restored_vmax_);
        for (double& u : controller_.integral) r.value(u);
    }

private:
    double eps1() const { return (h0_ - sim_.box.height()) / h0_; }
    double eps3() const { return (w0_ - sim_.box.width()) / w0_; }

    double edot_ = 0.0, inertial_ = 0.0;
    bool rate_set_ = false;
    double h0_ = 0.0, w0_ = 0.0;
    StressTarget target_;
    ServoController controller_;
    double vmax_given_ = -1.0;
    double restored_vmax_ = -1.0; ///< from a restart file, used by the next init only
};

} // namespace granula

GRANULA_FIX("biaxial", granula::BiaxialFix);
