// compute coordination: z* with iterative rattler removal, plain z, rattler fraction; a neighbour
// contact counted once whatever its number of points.
#include "styles/compute/coordination.h"
#include "support/Scene.h"

#include <gtest/gtest.h>

#include <cmath>

namespace granula::test {
namespace {

/// A scene of n discs whose contact table is written by hand (the compute only reads it).
struct HandTable {
    Scene s;
    explicit HandTable(int n) {
        s.box(-100, 100, -100, 100, false);
        for (int k = 0; k < n; ++k) s.disc({3.0 * k, 0.0}, 1.0);
        s.sim.contacts.step = s.sim.step;
    }
    void point(int i, int j, double fn = 1.0, std::uint32_t feature = 0) {
        ContactPoint p;
        p.i = i;
        p.j = j;
        p.fn = fn;
        p.feature = feature;
        p.n = {1, 0};
        s.sim.contacts.points.push_back(p);
        ++s.sim.serial;
    }
    CoordinationCompute& compute(const std::string& args = "") {
        s.sim.add_compute(std::make_unique<CoordinationCompute>(s.sim, "z", "all", words(args)));
        return dynamic_cast<CoordinationCompute&>(*s.sim.find_compute("z"));
    }
};

TEST(ComputeCoordination, KnownRattlersAreRemoved) {
    // Triangle 0-1-2, grain 3 touches only 0, grain 4 touches nothing.
    // Counts 3 2 2 1 0: z = 8/5; rattlers 3 and 4; then 0 keeps 2: z* = 2.
    HandTable h(5);
    h.point(0, 1);
    h.point(1, 2);
    h.point(0, 2);
    h.point(0, 3);
    auto& z = h.compute();
    EXPECT_DOUBLE_EQ(z.scalar(), 2.0);
    EXPECT_DOUBLE_EQ(z.vector(2), 8.0 / 5.0);
    EXPECT_DOUBLE_EQ(z.vector(3), 2.0 / 5.0);
    EXPECT_DOUBLE_EQ(z.vector(5), 3.0);
    EXPECT_DOUBLE_EQ(z.vector(6), 3.0);
    const auto& rattler = z.rattler_flags();
    EXPECT_EQ(std::vector<std::uint8_t>(rattler.begin(), rattler.end()),
              (std::vector<std::uint8_t>{0, 0, 0, 1, 1}));
}

TEST(ComputeCoordination, RemovalIsIterativeAlongAChain) {
    // Triangle 0-1-2 with a chain 0-3-4-5 hanging off it: 5 goes, then 4, then 3.
    // One pass would keep 3 and 4 (two neighbours each) and give z* = 12/5 instead of 2.
    HandTable h(6);
    h.point(0, 1);
    h.point(1, 2);
    h.point(0, 2);
    h.point(0, 3);
    h.point(3, 4);
    h.point(4, 5);
    auto& z = h.compute();
    EXPECT_DOUBLE_EQ(z.scalar(), 2.0);
    EXPECT_DOUBLE_EQ(z.vector(2), 2.0); // (3 + 2 + 2 + 2 + 2 + 1) / 6
    EXPECT_DOUBLE_EQ(z.vector(3), 0.5);
    EXPECT_DOUBLE_EQ(z.vector(5), 3.0);
}

TEST(ComputeCoordination, NeighbourContactCountsOnceAndTensionDoesNotCount) {
    // A square 0-1-2-3 with the diagonal 0-2; pair 0-1 has three points (a clump's type (iv)),
    // pair 1-2 two points; pair 2-3 carries no compression (fn = 0) and is not a contact.
    // Compressive neighbour counts 3 2 2 1 -> 3 is a rattler, then 2 has 2: z* = (2+2+2)/3 = 2
    // (a count of points would give more); Zc counts points: (3+3+2+2+1+1) / 3 = 4.
    HandTable h(4);
    h.point(0, 1, 1.0, 0);
    h.point(0, 1, 2.0, 1);
    h.point(0, 1, 0.5, 2);
    h.point(1, 2, 1.0, 0);
    h.point(1, 2, 1.0, 3);
    h.point(0, 2);
    h.point(2, 3, 0.0);
    h.point(0, 3);
    auto& z = h.compute();
    EXPECT_EQ(z.neighbour_counts(), (std::vector<int>{3, 2, 2, 1}));
    EXPECT_DOUBLE_EQ(z.scalar(), 2.0);
    EXPECT_DOUBLE_EQ(z.vector(4), 4.0);
    // With `points all`, the fn = 0 point counts: nobody is a rattler, z* = (3+2+3+2)/4.
    h.s.sim.remove_compute("z");
    auto& all = h.compute("points all");
    EXPECT_DOUBLE_EQ(all.scalar(), 2.5);
    EXPECT_DOUBLE_EQ(all.vector(3), 0.0);
}

TEST(ComputeCoordination, WallsCountOnlyWhenAsked) {
    // Grains 0 and 1 touch each other and the ylo wall (grain 0 with two points).
    HandTable h(2);
    h.point(0, 1);
    h.point(0, -1 - ylo, 1.0, 0);
    h.point(0, -1 - ylo, 1.0, 1);
    h.point(1, -1 - ylo, 1.0, 0);
    auto& z = h.compute();
    EXPECT_DOUBLE_EQ(z.vector(3), 1.0); // one neighbour each without the wall: both rattlers
    h.s.sim.remove_compute("z");
    auto& zw = h.compute("walls yes");
    EXPECT_EQ(zw.neighbour_counts(), (std::vector<int>{2, 2}));
    EXPECT_DOUBLE_EQ(zw.scalar(), 2.0);
    EXPECT_DOUBLE_EQ(zw.vector(3), 0.0);
    EXPECT_DOUBLE_EQ(zw.vector(6), 3.0); // 0-1, 0-wall, 1-wall
}

TEST(ComputeCoordination, LoadedHexagonalLatticeHasSixInside) {
    // R rows of m equal discs, alternate rows shifted by a radius, spacing 2r (1 - 1e-3): every
    // neighbour pair overlaps. Interior grains have 6 neighbours; in all R (m - 1) + (R - 1)(2m -
    // 1) pairs touch, so z = z* = 2 C / (R m) (no grain has fewer than 2).
    Scene s;
    const int rows = 7, m = 8;
    const double r = 0.5, a = 2 * r * (1 - 1e-3);
    s.box(-10, 20, -10, 20, false);
    for (int k = 0; k < rows; ++k)
        for (int i = 0; i < m; ++i)
            s.disc({a * (i + 0.5 * (k % 2)), a * std::sqrt(3.0) / 2 * k}, r);
    s.pair("kn 1e5 mu 0.5");
    s.integrator("verlet");
    s.dt(1e-4);
    s.sim.add_compute(std::make_unique<CoordinationCompute>(s.sim, "z", "all", Args{}));
    auto& z = dynamic_cast<CoordinationCompute&>(*s.sim.find_compute("z"));
    s.setup();
    const int contacts = rows * (m - 1) + (rows - 1) * (2 * m - 1);
    EXPECT_DOUBLE_EQ(z.scalar(), 2.0 * contacts / (rows * m));
    EXPECT_DOUBLE_EQ(z.vector(3), 0.0);
    const auto& counts = z.neighbour_counts();
    const auto& g = s.sim.grains;
    int interior = 0;
    for (std::size_t k = 0; k < g.count(); ++k) {
        const int row = static_cast<int>(std::lround(g.x[k].y / (a * std::sqrt(3.0) / 2)));
        const int col = static_cast<int>(std::lround(g.x[k].x / a - 0.5 * (row % 2)));
        if (row > 0 && row < rows - 1 && col > 0 && col < m - 1) {
            ++interior;
            EXPECT_EQ(counts[k], 6) << "grain at row " << row << " col " << col;
        }
    }
    EXPECT_EQ(interior, (rows - 2) * (m - 2));
}

TEST(ComputeCoordination, RejectsBadKeywordsAndStaleTables) {
    HandTable h(2);
    EXPECT_THROW(CoordinationCompute(h.s.sim, "z", "all", words("walls")), InputError);
    EXPECT_THROW(CoordinationCompute(h.s.sim, "z", "all", words("points some")), InputError);
    EXPECT_THROW(CoordinationCompute(h.s.sim, "z", "all", words("bogus 1")), InputError);
    auto& z = h.compute();
    h.s.sim.contacts.step = -1;
    ++h.s.sim.serial;
    EXPECT_THROW(z.scalar(), InputError);
}

} // namespace
} // namespace granula::test
