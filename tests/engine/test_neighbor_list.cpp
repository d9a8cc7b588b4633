// The broad phase (cell list + Verlet list with a skin over bounding circles) must find every
// touching member pair: the contact table of a dense, moving scene equals the brute-force O(N^2)
// set of touching member discs at every checked step, across many rebuilds. No contact is ever
// recorded between two members of the same clump.
#include "support/Scene.h"

#include "grains/Random.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <tuple>

namespace granula::test {
namespace {

using Key =
    std::tuple<int, int, int, int>; // grain a, grain b (a < b; -1 - side for a wall), members

std::set<Key> brute_force(const Simulation& sim) {
    const Grains& g = sim.grains;
    const Shapes& shapes = sim.shapes;
    struct Member {
        int grain, index;
        Vec2 x;
        double r;
    };
    std::vector<Member> members;
    for (std::size_t i = 0; i < g.count(); ++i) {
        const ShapeInfo& s = shapes[static_cast<std::size_t>(g.shape[i])];
        const double c = std::cos(g.theta[i]), sn = std::sin(g.theta[i]);
        for (int k = 0; k < s.count; ++k) {
            const std::size_t m = static_cast<std::size_t>(s.first + k);
            members.push_back({static_cast<int>(i), k,
                               g.x[i] + g.size[i] * rotate(shapes.member_centre[m], c, sn),
                               g.size[i] * shapes.member_radius[m]});
        }
    }
    std::set<Key> out;
    for (std::size_t p = 0; p < members.size(); ++p) {
        const Member& a = members[p];
        for (std::size_t q = p + 1; q < members.size(); ++q) {
            const Member& b = members[q];
            if (a.grain == b.grain) continue; // members of one clump never touch each other
            const double rs = a.r + b.r;
            if (norm2(b.x - a.x) < rs * rs) out.insert({a.grain, b.grain, a.index, b.index});
        }
        for (int side = 0; side < 4; ++side) {
            const Wall& w = sim.box.wall[side];
            if (!w.exists) continue;
            const double coord = side < 2 ? a.x.x : a.x.y;
            const double sign = (side == xlo || side == ylo) ? 1.0 : -1.0;
            if (a.r - sign * (coord - w.position) > 0.0)
                out.insert({a.grain, -1 - side, a.index, 0});
        }
    }
    return out;
}

std::set<Key> from_table(const Simulation& sim, int max_members) {
    std::set<Key> out;
    for (const ContactPoint& p : sim.contacts.points) {
        EXPECT_NE(p.i, p.j) << "a contact inside a clump";
        if (p.with_wall())
            out.insert({p.i, p.j, static_cast<int>(p.feature), 0});
        else
            out.insert({std::min(p.i, p.j), std::max(p.i, p.j),
                        static_cast<int>(p.feature) / max_members,
                        static_cast<int>(p.feature) % max_members});
    }
    return out;
}

/// A box of grains (clumps of `alpha` mixed with discs, or only discs when alpha = 0) with
/// random velocities and spins, falling into a dense pile under gravity, checked every 10 steps
/// over 3000 steps; at least `min_builds` rebuilds must happen.
void check_against_brute_force(double alpha, double skin_fraction, int min_builds) {
    Scene s;
    const double L = 1.0, R = 0.04;
    s.box(0, L, 0, L);
    s.pair("kn 1e3 mu 0.3 damping 0.3");
    s.gravity(30.0, 0.0, -1.0);
    const int trimer = alpha > 0 ? s.sim.shapes.add_trimer("t", alpha) : -1;
    std::mt19937_64 rng(11);
    const int per_row = 11;
    for (int k = 0; k < per_row * per_row; ++k) {
        const Vec2 x{(0.5 + k % per_row) * L / per_row, (0.5 + k / per_row) * L / per_row};
        const double size = R * (0.8 + 0.4 * uniform01(rng));
        const Vec2 v{uniform01(rng) - 0.5, uniform01(rng) - 0.5};
        if (trimer >= 0 && k % 4 != 0)
            s.grain(trimer, x, size, 6.3 * uniform01(rng), 1.0, v, 20.0 * (uniform01(rng) - 0.5));
        else
            s.disc(x, size * 0.9, 1.0, v, 20.0 * (uniform01(rng) - 0.5));
    }
    s.sim.neighbors.settings.skin = skin_fraction * R;
    s.record_contacts();
    s.integrator("verlet");
    s.dt(0.1 * std::sqrt(s.sim.min_grain_mass() / 1e5));
    s.setup();
    const int max_members = std::max(1, s.sim.shapes.max_features());
    long long checked = 0, contacts = 0, member_pairs_of_clumps = 0;
    for (int k = 0; k < 3000; ++k) {
        s.step();
        if (k % 10 != 0) continue;
        const std::set<Key> expected = brute_force(s.sim);
        const std::set<Key> found = from_table(s.sim, max_members);
        ASSERT_EQ(found, expected) << "step " << s.sim.step;
        ++checked;
        contacts += static_cast<long long>(found.size());
        for (const Key& key : found)
            if (std::get<1>(key) >= 0 && (std::get<2>(key) > 0 || std::get<3>(key) > 0))
                ++member_pairs_of_clumps;
    }
    EXPECT_EQ(checked, 300);
    EXPECT_GT(contacts, 2000) << "the scene must be dense enough to test anything";
    EXPECT_GE(s.sim.neighbors.builds, min_builds) << "the test must cross many rebuilds";
    ::testing::Test::RecordProperty("contacts_checked_builds",
                                    std::to_string(contacts) + " " + std::to_string(checked) + " " +
                                        std::to_string(s.sim.neighbors.builds));
    if (alpha > 0) {
        EXPECT_GT(member_pairs_of_clumps, 1000);
    }
}

TEST(NeighborList, ClumpContactsEqualBruteForceAcrossRebuilds) {
    check_against_brute_force(0.3, 0.05, 30);
}

TEST(NeighborList, DiscContactsEqualBruteForceAcrossRebuilds) {
    check_against_brute_force(0.0, 0.05, 30);
}

TEST(NeighborList, LargeSkinFindsTheSameContacts) {
    check_against_brute_force(0.4, 1.0, 3);
}

TEST(NeighborList, RebuildsOnlyPastHalfTheSkin) {
    // One disc moving at constant speed u, no contacts: the list is rebuilt when the
    // displacement since the last build exceeds skin / 2, i.e. every skin / (2 u dt) steps.
    Scene s;
    s.box(0, 100, 0, 100, false);
    s.pair("kn 1e5");
    s.disc({10, 10}, 1.0, 1.0, {1.0, 0.0});
    s.disc({50, 50}, 1.0);
    s.sim.neighbors.settings.skin = 0.1;
    s.integrator("verlet");
    s.dt(1e-3);
    s.setup();
    const long long builds0 = s.sim.neighbors.builds;
    s.step(10000); // travels 10 = 200 half-skins
    const long long rebuilds = s.sim.neighbors.builds - builds0;
    EXPECT_GE(rebuilds, 190);
    EXPECT_LE(rebuilds, 201);
}

} // namespace
} // namespace granula::test
