// compute contacts: the study's contact types, on hand-built pairs of clumps in each of the
// configurations (i)-(iv) (found by the real clump pair style) and on hand-written polygon
// contact points.
#include "support/Scene.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace granula::test {
namespace {

Compute& add_contacts(Scene& s, const std::string& args = "") {
    s.sim.add_compute(ComputeRegistry::instance().get("contacts", "compute style")(
        s.sim, "ct", "all", words(args)));
    return *s.sim.find_compute("ct");
}

TEST(ComputeContacts, ClumpPairsOfEachTypeAreClassified) {
    // Dimers: two discs of radius 1 at +-0.8 on the body x axis; triples: three at -1.6, 0, 1.6.
    // Touching discs sit 1.98 apart; every other disc pair is more than 2 apart.
    Scene s;
    s.box(-50, 150, -50, 50, false);
    const int dimer = s.sim.shapes.add_clump("dimer", {{-0.8, 0}, {0.8, 0}}, {1, 1});
    const int triple = s.sim.shapes.add_clump("triple", {{-1.6, 0}, {0, 0}, {1.6, 0}}, {1, 1, 1});
    const double up = std::numbers::pi / 2;
    // (i): the right disc of A touches the lower disc of an upright B.
    s.grain(dimer, {0, 0}, 1.0);
    s.grain(dimer, {0.8, 0.8 + 1.98}, 1.0, up);
    // (ii): the upper disc of an upright A touches both discs of a flat B (three discs).
    const double h = std::sqrt(1.98 * 1.98 - 0.64);
    s.grain(dimer, {30, -0.8}, 1.0, up);
    s.grain(dimer, {30, h}, 1.0);
    // (iii): two flat dimers stacked: two points, four discs.
    s.grain(dimer, {60, 0}, 1.0);
    s.grain(dimer, {60, 1.98}, 1.0);
    // (iv): two flat triples stacked: three points.
    s.grain(triple, {90, 0}, 1.0);
    s.grain(triple, {90, 1.98}, 1.0);
    s.pair("kn 1e5 mu 0.5");
    s.integrator("verlet");
    s.dt(1e-5);
    Compute& c = add_contacts(s);
    s.setup();
    ASSERT_EQ(s.sim.contacts.points.size(), 8u);
    const std::vector<double> expected{4, 8, 1, 1, 1, 1, 0, 0, 2, 2, 1, 3};
    for (std::size_t k = 0; k < expected.size(); ++k)
        EXPECT_EQ(c.vector(k + 1), expected[k]) << "element " << k + 1;
    for (std::size_t k = 2; k < expected.size(); ++k)
        EXPECT_DOUBLE_EQ(c.vector(k + 11), expected[k] / 4.0) << "element " << k + 11;
    EXPECT_EQ(c.scalar(), 4.0);
}

TEST(ComputeContacts, PolygonCornerEdgeAndEdgeEdge) {
    // Hand-written table: grains 0-1 one corner-edge point, 1-2 and 0-2 edge-edge (two points),
    // 2-3 a corner-edge point carrying no force (not a contact unless `points all`), and a wall
    // point (never counted).
    Scene s;
    s.box(-100, 100, -100, 100, false);
    for (int k = 0; k < 4; ++k) s.disc({3.0 * k, 0}, 1.0);
    auto point = [&](int i, int j, ContactType type, std::uint32_t feature, double fn) {
        ContactPoint p;
        p.i = i;
        p.j = j;
        p.type = type;
        p.feature = feature;
        p.fn = fn;
        s.sim.contacts.points.push_back(p);
    };
    point(0, 1, ContactType::corner_edge, 0, 1.0);
    point(1, 2, ContactType::edge_edge, 0, 1.0);
    point(1, 2, ContactType::edge_edge, 1, 2.0);
    point(0, 2, ContactType::edge_edge, 4, 1.0);
    point(0, 2, ContactType::edge_edge, 5, 1.0);
    point(2, 3, ContactType::corner_edge, 0, 0.0);
    point(3, -1, ContactType::corner_edge, 0, 1.0);
    s.sim.contacts.step = s.sim.step;
    Compute& c = add_contacts(s);
    // N* points (i) (ii) (iii) (iv) pCE pEE CE EE SC CC
    const std::vector<double> expected{3, 5, 0, 0, 0, 0, 1, 2, 1, 2, 1, 2};
    for (std::size_t k = 0; k < expected.size(); ++k)
        EXPECT_EQ(c.vector(k + 1), expected[k]) << "element " << k + 1;
    EXPECT_DOUBLE_EQ(c.vector(19), 1.0 / 3.0); // polygon CE fraction
    EXPECT_DOUBLE_EQ(c.vector(22), 2.0 / 3.0); // CC fraction
    s.sim.remove_compute("ct");
    Compute& all = add_contacts(s, "points all");
    EXPECT_EQ(all.vector(1), 4.0);
    EXPECT_EQ(all.vector(7), 2.0);
}

TEST(ComputeContacts, RejectsBadArguments) {
    Scene s;
    s.box(0, 1, 0, 1);
    EXPECT_THROW(add_contacts(s, "points"), InputError);
    EXPECT_THROW(add_contacts(s, "points most"), InputError);
    EXPECT_THROW(add_contacts(s, "walls yes"), InputError);
}

} // namespace
} // namespace granula::test
