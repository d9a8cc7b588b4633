// compute s2 (styles/compute/s2.h): S2 = 1 for any homogeneous strain, S2 = f for a strain
// localised in a band holding a fraction f of the triangles, and I_d against its closed form;
// the triangle rules `full` (Euler's count: the whole Delaunay triangulation) and `interior`
// (the boundary slivers peeled, exactly those built).
#include "input/DeckRunner.h"
#include "styles/compute/s2.h"
#include "support/Deck.h"
#include "support/Scene.h"
#include "support/TempDir.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <set>

namespace granula::test {
namespace {

S2Compute& add_s2(Scene& s, const Args& args = {}, const std::string& id = "s2") {
    auto c = std::make_unique<S2Compute>(s.sim, id, "all", args);
    S2Compute& ref = *c;
    s.sim.add_compute(std::move(c));
    return ref;
}

/// Number of points on the boundary of the convex hull, those along its edges included: the
/// hull's corners by Andrew's monotone chain, then every point on one of its edges.
std::size_t hull_points(const std::vector<Vec2>& points) {
    std::vector<Vec2> p = points;
    std::sort(p.begin(), p.end(),
              [](Vec2 a, Vec2 b) { return a.x < b.x || (a.x == b.x && a.y < b.y); });
    std::vector<Vec2> corners;
    const auto chain = [&](auto first, auto last) {
        const std::size_t start = corners.size();
        for (auto it = first; it != last; ++it) {
            while (corners.size() >= start + 2 &&
                   cross(corners.back() - corners[corners.size() - 2],
                         *it - corners[corners.size() - 2]) <= 0)
                corners.pop_back();
            corners.push_back(*it);
        }
        corners.pop_back(); // the last point starts the other chain
    };
    chain(p.begin(), p.end());
    chain(p.rbegin(), p.rend());
    std::size_t on = 0;
    for (const Vec2& q : points)
        for (std::size_t k = 0; k < corners.size(); ++k) {
            const Vec2 a = corners[k], b = corners[(k + 1) % corners.size()];
            const double along = dot(q - a, b - a);
            if (std::abs(cross(b - a, q - a)) <= 1e-12 * norm2(b - a) && along >= 0 &&
                along <= norm2(b - a)) {
                ++on;
                break;
            }
        }
    return on;
}

/// Triangles as sorted corner triples of reference positions, for finding one by its corners.
std::set<std::array<std::pair<double, double>, 3>> corner_sets(const S2Compute& s2) {
    std::set<std::array<std::pair<double, double>, 3>> out;
    for (const auto& t : s2.triangles()) {
        std::array<std::pair<double, double>, 3> c;
        for (int i = 0; i < 3; ++i) {
            const Vec2 p = s2.reference_positions()[t[i]];
            c[i] = {p.x, p.y};
        }
        std::sort(c.begin(), c.end());
        out.insert(c);
    }
    return out;
}

double smallest_angle_of(const S2Compute& s2) {
    double smallest = 180.0;
    for (const auto& t : s2.triangles())
        for (int i = 0; i < 3; ++i) {
            const Vec2 a = s2.reference_positions()[t[i]];
            const Vec2 u = s2.reference_positions()[t[(i + 1) % 3]] - a;
            const Vec2 v = s2.reference_positions()[t[(i + 2) % 3]] - a;
            smallest = std::min(smallest, std::atan2(std::abs(cross(u, v)), dot(u, v)) * 180 /
                                              std::numbers::pi);
        }
    return smallest;
}

TEST(ComputeS2, AffineDeformationOfRandomPointsGivesOne) {
    Scene s;
    s.box(-1, 11, -1, 11);
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u(0.0, 10.0);
    for (int k = 0; k < 200; ++k) s.disc({u(rng), u(rng)}, 0.01);
    S2Compute& s2 = add_s2(s, {"triangles", "full"});
    // Euler's formula for a triangulation of N points with h on the hull: 2N - 2 - h triangles
    // (vtkDelaunay2D left out some of the thin ones along the hull).
    const std::size_t h = hull_points(s.sim.grains.x);
    ASSERT_EQ(s2.triangles().size(), 2 * 200 - 2 - h);
    EXPECT_EQ(s2.excluded(), 0u);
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

// A triangular lattice (as above, m = 9 points on even rows) whose bottom row is bent into slivers:
// `bump` > 0 raises the odd points of the bottom row by `bump` (each then sits just above the
// hull edge joining its two neighbours: (m - 1) / 2 separate slivers on the hull);
// `arch` > 0 raises the inner points of the bottom row on a flat arch of height `arch` (the hull
// edge then joins the two bottom corners, and the m - 2 triangles between it and the arch are a
// fan of slivers of which only the outermost touches the hull at first).
struct BentLattice {
    static constexpr int rows = 11, m = 9;
    std::size_t n = 0, hull = 0;
    explicit BentLattice(Scene& s, double bump, double arch) {
        const double h = std::sqrt(3.0) / 2;
        s.box(-1, m + 1, -1, rows * h + 1);
        for (int k = 0; k < rows; ++k)
            for (int i = 0; i < (k % 2 ? m - 1 : m); ++i) {
                double y = k * h;
                if (k == 0 && i % 2 == 1) y += bump;
                if (k == 0) y += arch * i * (m - 1 - i) * 4.0 / ((m - 1) * (m - 1));
                s.disc({i + 0.5 * (k % 2), y}, 0.01);
                ++n;
            }
        hull = hull_points(s.sim.grains.x);
    }
    std::size_t euler() const { return 2 * n - 2 - hull; }
};

TEST(ComputeS2, FullKeepsHullSliversInteriorPeelsExactlyThem) {
    Scene s;
    const double bump = 0.02;
    BentLattice lattice(s, bump, 0.0);
    // By construction: the bottom row's (m + 1) / 2 even points stay on the hull, its odd ones
    // leave it; the top row (m points) and the x = 0 and x = m - 1 points of the other even rows.
    const int m = BentLattice::m, rows = BentLattice::rows, slivers = (m - 1) / 2;
    ASSERT_EQ(lattice.hull, static_cast<std::size_t>((m + 1) / 2 + m + 2 * ((rows + 1) / 2 - 2)));
    S2Compute& full = add_s2(s, {"triangles", "full"});
    ASSERT_EQ(full.rule(), S2Compute::Rule::full);
    ASSERT_EQ(full.triangles().size(), lattice.euler());
    EXPECT_EQ(full.excluded(), 0u);
    // Each sliver (2j, 0), (2j + 1, bump), (2j + 2, 0) is there, its smallest angle atan(bump).
    const auto sets = corner_sets(full);
    for (int j = 0; j < slivers; ++j) {
        std::array<std::pair<double, double>, 3> c{
            std::pair{2.0 * j, 0.0}, std::pair{2.0 * j + 1, bump}, std::pair{2.0 * j + 2, 0.0}};
        EXPECT_TRUE(sets.count(c)) << "sliver " << j;
    }
    EXPECT_NEAR(full.smallest_kept_angle(), std::atan(bump) * 180 / std::numbers::pi, 1e-9);
    EXPECT_NEAR(smallest_angle_of(full), full.smallest_kept_angle(), 1e-9);
    EXPECT_EQ(full.vector(2), static_cast<double>(lattice.euler()));
    EXPECT_EQ(full.vector(4), 0.0);

    S2Compute& interior = add_s2(s, {}, "s2i"); // the default
    ASSERT_EQ(interior.rule(), S2Compute::Rule::interior);
    EXPECT_EQ(interior.triangles().size(), lattice.euler() - slivers);
    EXPECT_EQ(interior.excluded(), static_cast<std::size_t>(slivers));
    EXPECT_EQ(interior.vector(4), static_cast<double>(slivers));
    // What is left: the lattice's own triangles, 30 degrees at least (the hull's sides).
    EXPECT_GT(interior.smallest_kept_angle(), 29.0);
    EXPECT_NEAR(smallest_angle_of(interior), interior.smallest_kept_angle(), 1e-9);
    const auto kept = corner_sets(interior);
    for (const auto& c : kept) EXPECT_TRUE(sets.count(c));
}

TEST(ComputeS2, InteriorPeelsAFanOfSliversAlongAFlatRow) {
    Scene s;
    BentLattice lattice(s, 0.0, 0.03);
    const int m = BentLattice::m, rows = BentLattice::rows, fan = m - 2;
    // The bottom row keeps only its two corners on the hull.
    ASSERT_EQ(lattice.hull, static_cast<std::size_t>(2 + m + 2 * ((rows + 1) / 2 - 2)));
    S2Compute& full = add_s2(s, {"triangles", "full"});
    ASSERT_EQ(full.triangles().size(), lattice.euler());
    EXPECT_LT(full.smallest_kept_angle(), 2.0);
    // Only the fan's outermost triangle has an edge on the hull: the others go one by one as
    // peeling exposes them, all m - 2 of them, and nothing else.
    S2Compute& interior = add_s2(s, {"triangles", "interior"}, "s2i");
    EXPECT_EQ(interior.excluded(), static_cast<std::size_t>(fan));
    EXPECT_EQ(interior.triangles().size(), lattice.euler() - fan);
    EXPECT_GT(interior.smallest_kept_angle(), 29.0);
}

TEST(ComputeS2, TrianglesRuleAndReferenceSurviveARestart) {
    // The rule is an argument of the compute (the restart file keeps them), the reference its
    // state: a reloaded compute has the same triangles, the same exclusions and the same S2.
    TempDir dir("s2");
    const std::string file = (dir / "s2.restart");
    Deck a;
    a.run("units si\ndimension 2\nregion box block 0 0.02 0 0.02\ncreate_box box\n"
          "create_grains 40 shape clump alpha 0.3 radius 0.001 area_ratio 2 density 2600 seed 5\n"
          "pair_style clump\npair_coeff * * kn 1e5 mu 0.5 damping 0.1\ntimestep 2e-5\n"
          "fix move all verlet\nfix down all gravity 9.81 vector 0 -1\nthermo 0\n"
          "compute f all s2 triangles full\ncompute i all s2\nrun 200\n"
          "write_restart " +
          file);
    Deck b;
    b.run("read_restart " + file);
    for (const char* id : {"f", "i"}) {
        auto& before = dynamic_cast<S2Compute&>(*a.sim().find_compute(id));
        auto& after = dynamic_cast<S2Compute&>(*b.sim().find_compute(id));
        EXPECT_EQ(after.rule(), before.rule()) << id;
        EXPECT_EQ(after.triangles(), before.triangles()) << id;
        EXPECT_EQ(after.excluded(), before.excluded()) << id;
        EXPECT_EQ(after.scalar(), before.scalar()) << id;
    }
    EXPECT_EQ(dynamic_cast<S2Compute&>(*b.sim().find_compute("f")).rule(), S2Compute::Rule::full);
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
    EXPECT_THROW(S2Compute(s.sim, "x", "all", Args{"triangles"}), InputError);
    EXPECT_THROW(S2Compute(s.sim, "x", "all", Args{"triangles", "hull"}), InputError);
    S2Compute& s2 = add_s2(s);
    EXPECT_THROW(s2.modify(Args{"nonsense"}), InputError);
    s.sim.grains.tag[0] = 99; // grain 1 is gone
    ++s.sim.serial;
    EXPECT_THROW(s2.scalar(), RunError);
}

TEST(ComputeS2, BadTrianglesValuesNameTheWordAndTheLine) {
    DeckRunner r;
    const std::string err = r.error("print ok\ncompute c all s2 triangles fulll\n");
    EXPECT_NE(err.find("deck:2:"), std::string::npos) << err;
    EXPECT_NE(err.find("'fulll'"), std::string::npos) << err;
    EXPECT_NE(err.find("full, interior"), std::string::npos) << err;
    const std::string missing = r.error("compute c all s2 triangles\n");
    EXPECT_NE(missing.find("deck:1:"), std::string::npos) << missing;
    EXPECT_NE(missing.find("'triangles' needs a value"), std::string::npos) << missing;
    const std::string word = r.error("\ncompute c all s2 triangle full\n");
    EXPECT_NE(word.find("deck:2:"), std::string::npos) << word;
    EXPECT_NE(word.find("'triangle'"), std::string::npos) << word;
}

} // namespace
} // namespace granula::test
