// compute s2 (styles/compute/s2.h): S2 = 1 for any homogeneous strain, S2 = f for a strain
// localised in a band holding a fraction f of the triangles, and I_d against its closed form.
#include "styles/compute/s2.h"
#include "support/Scene.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace granula::test {
namespace {

S2Compute& add_s2(Scene& s) {
    auto c = std::make_unique<S2Compute>(s.sim, "s2", "all", Args{});
    S2Compute& ref = *c;
    s.sim.add_compute(std::move(c));
    return ref;
}

TEST(ComputeS2, AffineDeformationOfRandomPointsGivesOne) {
    Scene s;
    s.box(-1, 11, -1, 11);
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u(0.0, 10.0);
    for (int k = 0; k < 200; ++k) s.disc({u(rng), u(rng)}, 0.01);
    S2Compute& s2 = add_s2(s);
    // Euler's formula for a triangulation of N points with h on the hull: 2N - 2 - h triangles,
    // so between N - 2 and 2N - 5.
    ASSERT_GE(s2.triangles().size(), 195u);
    ASSERT_LE(s2.triangles().size(), 395u);
    // x -> A x + c with G = A - I = [[a, b], [c, d]]: I_d = sqrt((a - d)^2 + (b + c)^2).
    const double a = 0.01, b = 0.004, c = -0.002, d = -0.006;
    auto& g = s.sim.grains;
    for (auto& x : g.x) x = Vec2{(1 + a) * x.x + b * x.y + 0.3, c * x.x + (1 + d) * x.y - 0.2};
    ++s.sim.serial;
    EXPECT_NEAR(s2.scalar(), 1.0, 1e-9);
    const double expected = std::sqrt((a - d) * (a - d) + (b + c) * (b + c));
    for (double id : s2.deviatoric_strain()) ASSERT_NEAR(id, expected, 1e-8 * expected);
    EXPECT_NEAR(s2.vector(3), expected, 1e-9);
}

TEST(ComputeS2, RigidMotionGivesNoStrainAndSurvivesRowSorting) {
    Scene s;
    s.box(-1, 11, -1, 11);
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<double> u(0.0, 10.0);
    for (int k = 0; k < 50; ++k) s.disc({u(rng), u(rng)}, 0.01);
    S2Compute& s2 = add_s2(s);
    // A shear of the reference, then the rows re-sorted as a neighbour rebuild would.
    auto& g = s.sim.grains;
    for (auto& x : g.x) x.x += 0.01 * x.y;
    std::vector<std::size_t> order(g.count());
    for (std::size_t k = 0; k < order.size(); ++k) order[k] = order.size() - 1 - k;
    g.permute(order);
    ++s.sim.serial;
    EXPECT_NEAR(s2.scalar(), 1.0, 1e-9);
    for (double id : s2.deviatoric_strain()) ASSERT_NEAR(id, 0.01, 1e-9);
    // Translation alone: every I_d vanishes (to rounding); with no motion at all S2 is 0.
    s2.take_reference();
    ++s.sim.serial;
    EXPECT_EQ(s2.scalar(), 0.0);
    for (auto& x : g.x) x += Vec2{0.5, -0.25};
    ++s.sim.serial;
    for (double id : s2.deviatoric_strain()) ASSERT_NEAR(id, 0.0, 1e-12);
}

TEST(ComputeS2, ShearBandOverFractionFOfTrianglesGivesF) {
    // A triangular lattice of R = 11 rows: even rows m points at x = 0..m-1, odd rows m - 1
    // points at x = 0.5..m-1.5, so both hull sides pass through even rows. Each of the R - 1
    // strips holds 2m - 3 equilateral triangles, and each pair of even rows 2 more on the hull:
    // Nt = (R - 1)(2m - 2). A simple shear gamma confined to rows 2..6 (u_x = gamma (y - y2)
    // clamped to the band) strains the 4 strips in it uniformly (I_d = gamma) and no other
    // triangle: f = 4 / (R - 1) = 0.4.
    Scene s;
    const int rows = 11, m = 8;
    const double h = std::sqrt(3.0) / 2;
    s.box(-1, m + 1, -1, rows * h + 1);
    for (int k = 0; k < rows; ++k)
        for (int i = 0; i < (k % 2 ? m - 1 : m); ++i) s.disc({i + 0.5 * (k % 2), k * h}, 0.01);
    S2Compute& s2 = add_s2(s);
    ASSERT_EQ(s2.triangles().size(), static_cast<std::size_t>((rows - 1) * (2 * m - 2)));
    const double gamma = 0.02, y2 = 2 * h, y6 = 6 * h;
    for (auto& x : s.sim.grains.x) x.x += gamma * (std::clamp(x.y, y2, y6) - y2);
    ++s.sim.serial;
    EXPECT_NEAR(s2.scalar(), 0.4, 1e-12);
    // Every triangle is either in the band with I_d = gamma or outside with I_d = 0.
    const auto& ref = s2.reference_positions();
    const auto& id = s2.deviatoric_strain();
    int inside = 0;
    for (std::size_t t = 0; t < id.size(); ++t) {
        bool in = true;
        for (int c : s2.triangles()[t]) in = in && ref[c].y > y2 - 1e-9 && ref[c].y < y6 + 1e-9;
        inside += in;
        ASSERT_NEAR(id[t], in ? gamma : 0.0, 1e-12);
    }
    EXPECT_EQ(inside, 4 * (2 * m - 2));
}

TEST(ComputeS2, IndexOfSyntheticStrains) {
    EXPECT_DOUBLE_EQ(S2Compute::s2_index({1, 1, 1, 1}), 1.0);
    EXPECT_DOUBLE_EQ(S2Compute::s2_index({2, 0, 0, 0}), 0.25);
    // (1 + 3)^2 / (2 (1 + 9)) = 0.8
    EXPECT_DOUBLE_EQ(S2Compute::s2_index({1, 3}), 0.8);
    EXPECT_EQ(S2Compute::s2_index({0, 0}), 0.0);
}

TEST(ComputeS2, RejectsUnknownKeywordsAndLostGrains) {
    Scene s;
    s.box(0, 10, 0, 10);
    for (int k = 0; k < 5; ++k) s.disc({1.0 + k, 1.0 + (k * k) % 3}, 0.1);
    EXPECT_THROW(S2Compute(s.sim, "x", "all", Args{"bogus"}), InputError);
    S2Compute& s2 = add_s2(s);
    EXPECT_THROW(s2.modify(Args{"nonsense"}), InputError);
    s.sim.grains.tag[0] = 99; // grain 1 is gone
    ++s.sim.serial;
    EXPECT_THROW(s2.scalar(), RunError);
}

} // namespace
} // namespace granula::test
