#include "styles/pair/clump.h"

#include "contact/PairForces.h"
#include "core/Binary.h"
#include "grains/Orientation.h"
#include "run/Simulation.h"

#include <algorithm>
#include <cmath>

namespace granula {

ClumpPair::ClumpPair(Simulation& sim, const Args& args) : Pair(sim) {
    if (!args.empty())
        throw InputError("Illegal pair_style clump command: unexpected '" + args[0] + "'");
}

void ClumpPair::coeff(const Args& args) {
    coeff_.parse(args, "clump");
}

void ClumpPair::reset_history() {
    history_.clear();
    wall_history_.clear();
    builds_seen_ = -1;
    wall_candidates_.invalidate();
}

void ClumpPair::init() {
    coeff_.check("clump");
    const Shapes& shapes = sim_.shapes;
    all_discs_ = true;
    for (std::size_t s = 0; s < shapes.count(); ++s) {
        if (shapes[s].kind == ShapeKind::polygon)
            throw InputError("pair_style clump cannot handle polygon shape '" + shapes[s].name +
                             "': use pair_style polygon/shadow");
        if (shapes[s].kind == ShapeKind::clump) all_discs_ = false;
    }
    max_members_ = std::max(1, shapes.max_features());
    size_buffers();
    init_step_ = sim_.step;
    setup_pending_ = true;
    wall_candidates_.invalidate(); // grains or walls may have been changed by the deck
}

void ClumpPair::size_buffers() {
    const Shapes& shapes = sim_.shapes;
    mu_override_ = std::any_of(sim_.grains.mu.begin(), sim_.grains.mu.end(),
                               [](double m) { return m >= 0.0; });
    const std::size_t n = sim_.grains.count();
    member_first_.assign(n + 1, 0);
    for (std::size_t i = 0; i < n; ++i)
        member_first_[i + 1] = member_first_[i] + shapes[sim_.grains.shape[i]].count;
    member_x_.resize(member_first_[n]);
    member_r_.resize(member_first_[n]);
    bound_.resize(n);
}

void ClumpPair::refresh_members() {
    const Grains& g = sim_.grains;
    const Shapes& shapes = sim_.shapes;
    const std::size_t n = g.count();
    for (std::size_t i = 0; i < n; ++i) bound_[i] = g.size[i] * shapes[g.shape[i]].bounding_radius;
    if (all_discs_) return;
    cos_sin(g.theta, cos_, sin_);
    for (std::size_t i = 0; i < n; ++i) {
        const ShapeInfo& s = shapes[g.shape[i]];
        const double c = cos_[i], sn = sin_[i], scale = g.size[i];
        int m = member_first_[i];
        for (int k = 0; k < s.count; ++k, ++m) {
            member_x_[m] = g.x[i] + scale * rotate(shapes.member_centre[s.first + k], c, sn);
            member_r_[m] = scale * shapes.member_radius[s.first + k];
        }
    }
}

template <bool Discs, bool Friction, bool Record> void ClumpPair::compute_grains(double spring_dt) {
    Grains& g = sim_.grains;
    const NeighborList& nl = sim_.neighbors;
    const ContactLaw& law = coeff_.grain;
    const double dt = spring_dt;
    const double sqrt_kn2 = 2.0 * law.zeta * std::sqrt(law.kn);
    const int n = static_cast<int>(g.count());
    const double* bound = bound_.data();
    auto& table = sim_.contacts.points;
    double max_overlap = 0.0;
    ContactLaw point_law = law;

    for (int i = 0; i < n; ++i) {
        const Vec2 xi = g.x[i];
        const double ri = bound[i];
        for (int p = nl.first[i]; p < nl.first[i + 1]; ++p) {
            const int j = nl.partner[p];
            const Vec2 dij = g.x[j] - xi;
            const double reach = ri + bound[j];
            if (norm2(dij) >= reach * reach) continue;
            // The pair's damping coefficient, computed at its first point in contact: most
            // neighbour pairs of clumps overlap by bounding circle only.
            double gn = -1.0;
            auto damping = [&] {
                if (gn < 0.0)
                    gn = sqrt_kn2 * std::sqrt(g.mass[i] * g.mass[j] / (g.mass[i] + g.mass[j]));
                return gn;
            };
            if constexpr (Friction) point_law.mu = pair_friction(g, i, j, law.mu, mu_override_);
            const std::size_t table_start = table.size();
            int points = 0;

            auto point = [&](Vec2 xa, double ra, Vec2 xb, double rb, std::uint32_t feature) {
                const Vec2 d = xb - xa;
                const double dist2 = norm2(d);
                const double rsum = ra + rb;
                if (dist2 >= rsum * rsum) return;
                const double dist = std::sqrt(dist2);
                const Vec2 nrm = dist > 0 ? (1.0 / dist) * d : Vec2{1.0, 0.0};
                const double h = rsum - dist;
                const Vec2 x = xa + (ra - 0.5 * h) * nrm;
                const Vec2 vrel =
                    (g.v[j] + cross(g.omega[j], x - g.x[j])) - (g.v[i] + cross(g.omega[i], x - xi));
                double xi_t = 0.0;
                if constexpr (Friction) xi_t = history_.previous_xi(p, feature);
                const ContactForce cf =
                    contact_force(point_law, h, nrm, vrel, damping(), xi_t, dt, Friction);
                if constexpr (Friction) history_.store(p, Spring{feature, xi_t, {}});
                const Vec2 F = cf.fn * nrm + cf.ft * perp(nrm);
                apply_pair_force(g, i, j, x, F);
                // Compare before dividing: the ratio is needed only when it is a new maximum.
                const double rmin = std::min(ra, rb);
                if (h > max_overlap * rmin) max_overlap = h / rmin;
                ++points;
                if constexpr (Record)
                    table.push_back(ContactPoint{i, j, feature, x, nrm, h, cf.fn, cf.ft,
                                                 ContactType::disc, 1, cf.sliding});
            };

            if constexpr (Discs) {
                point(xi, ri, g.x[j], bound[j], 0u);
            } else {
                const int ai0 = member_first_[i], ai1 = member_first_[i + 1];
                const int bj0 = member_first_[j], bj1 = member_first_[j + 1];
                for (int a = ai0; a < ai1; ++a)
                    for (int b = bj0; b < bj1; ++b)
                        point(member_x_[a], member_r_[a], member_x_[b], member_r_[b],
                              static_cast<std::uint32_t>((a - ai0) * max_members_ + (b - bj0)));
            }
            if constexpr (Record)
                for (std::size_t k = table_start; k < table.size(); ++k)
                    table[k].points_in_pair = static_cast<std::uint8_t>(std::min(points, 255));
        }
    }
    max_overlap_ = max_overlap;
}

template <bool Discs, bool Friction, bool Record> void ClumpPair::compute_walls(double spring_dt) {
    Grains& g = sim_.grains;
    Box& box = sim_.box;
    const ContactLaw& law = coeff_.wall;
    const double dt = spring_dt;
    const double* bound = bound_.data();
    auto& table = sim_.contacts.points;
    double max_overlap = max_overlap_;
    const double damp = 2.0 * law.zeta * std::sqrt(law.kn);
    ContactLaw point_law = law;

    for (int side = 0; side < 4; ++side) {
        Wall& wall = box.wall[side];
        if (!wall.exists) continue;
        const Vec2 inward = Box::normal(side);
        const Vec2 nrm = -inward; // from the grain (i) to the wall (j)
        const double sign = (side == xlo || side == ylo) ? 1.0 : -1.0;
        const Vec2 wall_velocity = side < 2 ? Vec2{wall.velocity, 0.0} : Vec2{0.0, wall.velocity};
        for (int i : wall_candidates_[side]) {
            const double coord = side < 2 ? g.x[i].x : g.x[i].y;
            const double gap = sign * (coord - wall.position); // centre's distance inside the wall
            if (gap >= bound[i]) continue;
            const std::size_t slot = 4 * static_cast<std::size_t>(i) + side;
            const double gn = damp * std::sqrt(g.mass[i]);
            if constexpr (Friction)
                point_law.mu = mu_override_ && g.mu[i] >= 0 ? std::min(g.mu[i], law.mu) : law.mu;
            const std::size_t table_start = table.size();
            int points = 0;
            auto member = [&](Vec2 xa, double ra, std::uint32_t feature) {
                const double ca = side < 2 ? xa.x : xa.y;
                const double h = ra - sign * (ca - wall.position);
                if (h <= 0.0) return;
                const Vec2 x = xa + (ra - 0.5 * h) * nrm;
                const Vec2 vrel = wall_velocity - (g.v[i] + cross(g.omega[i], x - g.x[i]));
                double xi_t = 0.0;
                if constexpr (Friction) xi_t = wall_history_.previous_xi(slot, feature);
                const ContactForce cf =
                    contact_force(point_law, h, nrm, vrel, gn, xi_t, dt, Friction);
                if constexpr (Friction) wall_history_.store(slot, Spring{feature, xi_t, {}});
                const Vec2 F = cf.fn * nrm + cf.ft * perp(nrm);
                g.f[i] -= F;
                g.torque[i] -= cross(x - g.x[i], F);
                wall.force += cf.fn;
                wall.shear += cf.ft;
                wall.stiffness_sum += law.kn;
                wall.damping_sum += gn;
                ++wall.contacts;
                if (h > max_overlap * ra) max_overlap = h / ra;
                ++points;
                if constexpr (Record)
                    table.push_back(ContactPoint{i, -1 - side, feature, x, nrm, h, cf.fn, cf.ft,
                                                 ContactType::disc, 1, cf.sliding});
            };
            if constexpr (Discs) {
                member(g.x[i], bound[i], 0u);
            } else {
                for (int a = member_first_[i]; a < member_first_[i + 1]; ++a)
                    member(member_x_[a], member_r_[a],
                           static_cast<std::uint32_t>(a - member_first_[i]));
            }
            if constexpr (Record)
                for (std::size_t k = table_start; k < table.size(); ++k)
                    table[k].points_in_pair = static_cast<std::uint8_t>(std::min(points, 255));
        }
    }
    max_overlap_ = max_overlap;
}

void ClumpPair::compute() {
    const NeighborList& nl = sim_.neighbors;
    const std::size_t n = sim_.grains.count();
    if (member_first_.size() != n + 1) size_buffers(); // grains added or removed mid-run
    refresh_members();
    wall_candidates_.update(sim_.grains, sim_.box, sim_.neighbors, bound_);
    // The run's setup recomputes the forces of a step already integrated: the springs keep their
    // elongation (LAMMPS's shearupdate = 0 in setup), so that splitting a run changes nothing.
    const bool setup = setup_pending_ && sim_.step == init_step_;
    setup_pending_ = false;
    const double spring_dt = setup ? 0.0 : sim_.dt;
    const bool grain_friction = coeff_.grain.frictional() || mu_override_;
    const bool wall_friction = coeff_.wall.frictional() || mu_override_;
    if (grain_friction) {
        if (nl.builds != builds_seen_) {
            history_.remap_current(nl.previous_index);
            builds_seen_ = nl.builds;
        }
        history_.begin_step(nl.pair_count());
    } else {
        history_.clear();
        builds_seen_ = -1;
    }
    if (wall_friction)
        wall_history_.begin_step(4 * n);
    else
        wall_history_.clear();
    const bool record = sim_.contacts.record;
    if (record) {
        sim_.contacts.points.clear();
        sim_.contacts.step = sim_.step;
    }
    // One dispatch per step to the kernels the scene needs.
    auto grains = [&]<bool D, bool F>() {
        record ? compute_grains<D, F, true>(spring_dt) : compute_grains<D, F, false>(spring_dt);
    };
    auto walls = [&]<bool D, bool F>() {
        record ? compute_walls<D, F, true>(spring_dt) : compute_walls<D, F, false>(spring_dt);
    };
    if (all_discs_) {
        grain_friction ? grains.operator()<true, true>() : grains.operator()<true, false>();
        wall_friction ? walls.operator()<true, true>() : walls.operator()<true, false>();
    } else {
        grain_friction ? grains.operator()<false, true>() : grains.operator()<false, false>();
        wall_friction ? walls.operator()<false, true>() : walls.operator()<false, false>();
    }
}

void ClumpPair::write_state(BinaryWriter& w) const {
    w.vector(history_.current());
    w.vector(history_.current_begin());
    w.vector(history_.current_count());
    w.vector(wall_history_.current());
    w.vector(wall_history_.current_begin());
    w.vector(wall_history_.current_count());
    w.value(builds_seen_);
}

void ClumpPair::read_state(BinaryReader& r) {
    std::vector<Spring> s;
    std::vector<std::uint32_t> b, c;
    r.vector(s);
    r.vector(b);
    r.vector(c);
    history_.set_current(std::move(s), std::move(b), std::move(c));
    r.vector(s);
    r.vector(b);
    r.vector(c);
    wall_history_.set_current(std::move(s), std::move(b), std::move(c));
    r.value(builds_seen_);
}

} // namespace granula

GRANULA_PAIR("clump", granula::ClumpPair);
