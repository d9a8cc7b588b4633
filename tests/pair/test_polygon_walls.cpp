// pair_style polygon/shadow against the walls: the points it applies its law at are those of
// collide_wall() (src/geometry/ShadowOverlap) on the plain polygon, for every polygon family. The
// style hands collide_wall() a polygon of at most soa_width vertices as its padded block, whose
// depths collide_wall() computes all at once with no branch per vertex (unless more than four
// are within alert); any other polygon through the loop over its vertices. The reference here is
// collide_wall() on the world-frame polygon rebuilt from the grain's state, by the refresh's own
// operations (the same doubles), without a block, so the points must agree bit for bit: feature
// ids, positions, normals, depths, types and point counts, in order.
#include "geometry/ShadowOverlap.h"
#include "grains/Orientation.h"
#include "support/Scene.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <numbers>
#include <random>
#include <sstream>
#include <string>
#include <vector>

using namespace granula;

namespace {

constexpr double pi = std::numbers::pi;

/// Grain row i's polygon in the world frame now, as the refresh computes it (libmvec's cos and
/// sin of the angle, the body-frame vertex rotated, scaled and moved).
std::vector<Vec2> world_vertices(const Simulation& sim, int i) {
    const Grains& g = sim.grains;
    std::vector<double> c, s;
    cos_sin(g.theta, c, s);
    const ShapeInfo& shape = sim.shapes[g.shape[i]];
    std::vector<Vec2> v;
    for (int k = 0; k < shape.count; ++k)
        v.push_back(g.x[i] + g.size[i] * rotate(sim.shapes.vertex[shape.first + k], c[i], s[i]));
    return v;
}

/// Every wall point of the last step against collide_wall's, grain by grain and side by side.
/// Returns how many points were compared, or -1 when the point counts differ.
int expect_collide_walls_points(const Simulation& sim, double alert) {
    std::map<std::pair<int, int>, std::vector<ContactPoint>> got;
    for (const ContactPoint& p : sim.contacts.points)
        if (p.with_wall()) got[{p.i, p.wall_side()}].push_back(p);
    int compared = 0;
    for (int i = 0; i < static_cast<int>(sim.grains.count()); ++i) {
        const std::vector<Vec2> v = world_vertices(sim, i);
        PolygonView view;
        view.vertex = v.data();
        view.n = static_cast<int>(v.size());
        view.centre = sim.grains.x[i];
        for (int side = 0; side < 4; ++side) {
            const Wall& wall = sim.box.wall[side];
            const Vec2 inward = Box::normal(side);
            const Vec2 point = side < 2 ? Vec2{wall.position, 0.0} : Vec2{0.0, wall.position};
            ShadowPoint ref[4];
            const int count = collide_wall(view, point, inward, alert, ref);
            std::vector<ShadowPoint> penetrating;
            for (int k = 0; k < count; ++k)
                if (ref[k].h > 0.0) penetrating.push_back(ref[k]);
            const auto it = got.find({i, side});
            const std::size_t n = it == got.end() ? 0 : it->second.size();
            if (n != penetrating.size()) {
                ADD_FAILURE() << "grain " << i << " side " << side << ": " << n << " points, "
                              << penetrating.size() << " by collide_wall";
                return -1;
            }
            for (std::size_t k = 0; k < n; ++k) {
                const ContactPoint& p = it->second[k];
                const ShadowPoint& q = penetrating[k];
                EXPECT_EQ(p.feature, q.id);
                EXPECT_EQ(p.x.x, q.x.x);
                EXPECT_EQ(p.x.y, q.x.y);
                EXPECT_EQ(p.n.x, q.n.x);
                EXPECT_EQ(p.n.y, q.n.y);
                EXPECT_EQ(p.overlap, q.h);
                EXPECT_EQ(p.type, q.type);
                EXPECT_EQ(p.points_in_pair, penetrating.size());
                ++compared;
            }
        }
    }
    return compared;
}

struct Family {
    const char* name;
    double alert;
};

std::string family_name(const ::testing::TestParamInfo<Family>& info) {
    return info.param.name;
}

class PolygonWalls : public ::testing::TestWithParam<Family> {};

// Triangles, squares and hexagons (padded blocks) and octagons (the general path) thrown at the
// four walls of a box, corner first, edge first and at random, compared at every step of the
// rebound.
TEST_P(PolygonWalls, EveryWallPointIsCollideWallsOwn) {
    const double alert = GetParam().alert;
    std::ostringstream coeff;
    coeff.precision(17);
    coeff << "kn 1e4 mu 0.4 damping 0.1 alert " << alert;
    test::Scene s;
    s.pair_style("polygon/shadow");
    s.pair(coeff.str());
    std::vector<int> shapes{
        s.hexagon_shape(0.3), s.hexagon_shape(0.5),
        s.polygon_shape("square", {{-0.7, -0.7}, {0.7, -0.7}, {0.7, 0.7}, {-0.7, 0.7}})};
    std::vector<Vec2> octagon;
    for (int k = 0; k < 8; ++k)
        octagon.push_back({std::cos(2 * pi * k / 8 + 0.1), std::sin(2 * pi * k / 8 + 0.1)});
    shapes.push_back(s.polygon_shape("octagon", octagon));
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    // Along each wall, three grains of each shape 1.2 from it, heading for it at speed 0.5-1:
    // one at a random angle, one with vertex 0 in front, one with edge n-1 (vertex n-1 to vertex
    // 0) nearly flat to the wall (so that the padding's copies of vertex 0, in a block of fewer
    // than soa_width vertices, are in play).
    const double L = 34.0;
    s.box(0, L, 0, L);
    for (int side = 0; side < 4; ++side) {
        const Vec2 inward = Box::normal(side);
        const double facing = std::atan2(-inward.y, -inward.x); // world angle towards the wall
        int slot = 0;
        for (const int shape : shapes) {
            const ShapeInfo& info = s.sim.shapes[shape];
            const Vec2 v0 = s.sim.shapes.vertex[info.first];
            const Vec2 edge = s.sim.shapes.edge_normal[info.first + info.count - 1];
            const double angles[3] = {2 * pi * u(rng), facing - std::atan2(v0.y, v0.x) + 0.05,
                                      facing - std::atan2(edge.y, edge.x) + 1e-3};
            for (const double angle : angles) {
                const double along = 2.0 + 2.5 * slot++;
                const double off = 1.2;
                const Vec2 x = side == xlo   ? Vec2{off, along}
                               : side == xhi ? Vec2{L - off, L - along}
                               : side == ylo ? Vec2{L - along, off}
                                             : Vec2{along, L - off};
                const double speed = 0.5 + 0.5 * u(rng);
                s.grain(shape, x, 1.0, angle, 1.0, -speed * inward, 0.5 * (u(rng) - 0.5));
            }
        }
    }
    s.integrator("verlet");
    s.record_contacts();
    s.dt(2e-4);
    s.setup();
    int compared = 0, steps_with_points = 0;
    for (int step = 0; step < 4000; ++step) {
        s.step();
        const int n = expect_collide_walls_points(s.sim, alert);
        ASSERT_GE(n, 0) << "step " << step;
        compared += n;
        steps_with_points += n > 0 ? 1 : 0;
    }
    // Every grain hit its wall: thousands of points, over a good part of the steps.
    EXPECT_GT(compared, 5000);
    EXPECT_GT(steps_with_points, 400);
}

INSTANTIATE_TEST_SUITE_P(Alerts, PolygonWalls,
                         ::testing::Values(Family{"alert0", 0.0}, Family{"alert0_3", 0.3},
                                           // Five vertices of a hexagon within alert: the padded
                                           // path hands the grain to collide_wall.
                                           Family{"alert1_8", 1.8}),
                         family_name);

} // namespace
