// compute ID group stress [love_weber yes|no] [points compressive|all]
//
// Stresses of the sample, per unit thickness [N/m], compression positive
// (doc/model/observables.md; Szarf et al. 2011, sec. 4).
//
// From the walls, with F^w the force the grains push on wall w (its normal force along the
// outward normal plus its shear along the tangent) and r^w the wall's position relative to the
// box centre along its normal ((-W/2, 0) for xlo, (0, H/2) for yhi, ...):
//     sigma_ij = (1/A) sum_w F^w_i r^w_j,    A = W H,
// so sigma_xx = (F_xlo + F_xhi) / (2 H), sigma_yy = (F_ylo + F_yhi) / (2 W) and the shears give
// the off-diagonal terms. sigma1 = sigma_yy (vertical, the axial direction of the biaxial test),
// sigma3 = sigma_xx (lateral); t = (sigma1 - sigma3)/2, s = (sigma1 + sigma3)/2, eta = t/s and
// the friction angle phi = asin(eta), in DEGREES.
//
// The Love-Weber tensor from the contact table (compressive points by default):
//     sigma_ij = (1/A) sum_c f_i l_j,
// f the force of the point on its second body (grain j or a wall) and l the branch vector: from
// the centre of grain i to the centre of grain j, or to the contact point for a wall contact.
// Grain pairs count when both grains are in the group. In static equilibrium, summing grain by
// grain shows it equals the wall tensor (with the wall forces at their contact points).
//
// Output: vector
//   [1] sigma1  [2] sigma3  [3] t  [4] s  [5] eta  [6] phi [deg]
//   [7] wall xx  [8] wall yy  [9] wall xy  [10] wall yx
//   [11] LW xx  [12] LW yy  [13] LW xy  [14] LW yx     (0 with love_weber no)
// Scalar: eta. Cost: O(1) for the wall terms; O(contact points) for Love-Weber, which also makes
// the pair style record the contact table (`love_weber no` avoids both).
#include "api/Style.h"
#include "run/Simulation.h"
#include "styles/compute/contact_pairs.h"

#include <cmath>
#include <numbers>

namespace granula {

class StressCompute : public Compute {
public:
    StressCompute(Simulation& sim, const std::string& id, const std::string& group,
                  const Args& args)
        : Compute(sim, id, group), bit_(sim.groups.bit(group)) {
        for (std::size_t k = 0; k < args.size(); k += 2) {
            const std::string& w = args[k];
            if (w != "love_weber" && w != "points")
                unknown_keyword(w, "compute stress", "love_weber points");
            if (k + 1 >= args.size())
                throw InputError("compute stress: missing value after '" + w + "'");
            const std::string& v = args[k + 1];
            if (w == "love_weber")
                love_weber_ = parse_bool(v, "compute stress love_weber");
            else if (v == "compressive")
                selection_ = PointSelection::compressive;
            else if (v == "all")
                selection_ = PointSelection::all;
            else
                throw InputError("compute stress: unknown points '" + v +
                                 "'. Valid choices are: compressive all");
        }
    }
    void init() override { bit_ = sim_.groups.bit(group_); }
    bool needs_contacts() const override { return love_weber_; }
    bool has_scalar() const override { return true; }
    std::size_t vector_size() const override { return 14; }

protected:
    double compute_scalar() override { return vector(5); }
    void compute_vector(std::vector<double>& out) override {
        const Box& box = sim_.box;
        if (!box.defined)
            throw InputError("Compute stress '" + id_ + "' used before the box is defined");
        const double area = box.area();
        if (!(area > 0.0))
            throw RunError("Compute stress '" + id_ + "': the walls enclose no area");
        double wall[4] = {0, 0, 0, 0}; // xx, yy, xy, yx
        const double half[4] = {-0.5 * box.width(), 0.5 * box.width(), -0.5 * box.height(),
                                0.5 * box.height()};
        for (int side = 0; side < 4; ++side) {
            const Wall& w = box.wall[side];
            if (!w.exists) continue;
            const Vec2 n = -Box::normal(side);
            const Vec2 f = w.force * n + w.shear * perp(n);
            if (side < 2) {
                wall[0] += f.x * half[side];
                wall[3] += f.y * half[side];
            } else {
                wall[1] += f.y * half[side];
                wall[2] += f.x * half[side];
            }
        }
        for (double& c : wall) c /= area;
        const double s1 = wall[1], s3 = wall[0];
        const double t = 0.5 * (s1 - s3), s = 0.5 * (s1 + s3);
        const double eta = s != 0.0 ? t / s : 0.0;
        const double phi = std::asin(std::clamp(eta, -1.0, 1.0)) * 180.0 / std::numbers::pi;
        double lw[4] = {0, 0, 0, 0};
        if (love_weber_) {
            require_current(sim_.contacts, sim_.step, "stress", id_);
            const Grains& g = sim_.grains;
            auto in_group = [&](int row) { return row < 0 || (g.mask[row] & bit_) != 0; };
            for (const ContactPoint& p : sim_.contacts.points) {
                if (selection_ == PointSelection::compressive && !(p.fn > 0.0)) continue;
                if (!in_group(p.i) || !in_group(p.j)) continue;
                const Vec2 l = p.with_wall() ? p.x - g.x[p.i] : g.x[p.j] - g.x[p.i];
                const Vec2 f = p.force();
                lw[0] += f.x * l.x;
                lw[1] += f.y * l.y;
                lw[2] += f.x * l.y;
                lw[3] += f.y * l.x;
            }
            for (double& c : lw) c /= area;
        }
        out = {s1,      s3,      t,       s,     eta,   phi,   wall[0],
               wall[1], wall[2], wall[3], lw[0], lw[1], lw[2], lw[3]};
    }

private:
    std::uint32_t bit_;
    bool love_weber_ = true;
    PointSelection selection_ = PointSelection::compressive;
};

} // namespace granula

GRANULA_COMPUTE("stress", granula::StressCompute);
