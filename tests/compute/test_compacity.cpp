// compute compacity: exact grain areas (a clump is the union of its discs) over the box area.
#include "support/Scene.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace granula::test {
namespace {

Compute& add_compute(Scene& s, const std::string& id, const std::string& style,
                     const std::string& args = "", const std::string& group = "all") {
    s.sim.add_compute(
        ComputeRegistry::instance().get(style, "compute style")(s.sim, id, group, words(args)));
    return *s.sim.find_compute(id);
}

TEST(ComputeCompacity, DimerClumpHasTheLensSubtracted) {
    // Two discs of radius r at distance d: 2 pi r^2 minus the lens
    // 2 r^2 acos(d / 2r) - (d / 2) sqrt(4 r^2 - d^2).
    Scene s;
    s.box(0, 4, 0, 3);
    const double r = 1.0, d = 1.2;
    const int shape = s.sim.shapes.add_clump("dimer", {{-d / 2, 0}, {d / 2, 0}}, {r, r});
    s.grain(shape, {2, 1.5}, 0.5, 0.3);
    Compute& c = add_compute(s, "xi", "compacity");
    const double lens = 2 * r * r * std::acos(d / (2 * r)) - 0.5 * d * std::sqrt(4 * r * r - d * d);
    const double area = 0.25 * (2 * std::numbers::pi * r * r - lens); // scale 0.5
    EXPECT_NEAR(c.scalar(), area / 12.0, 1e-12);
    EXPECT_NEAR(c.vector(2), area, 1e-12);
    EXPECT_NEAR(c.vector(3), 12.0, 1e-12);
}

TEST(ComputeCompacity, StudyTrimerHasTheClosedFormUnionArea) {
    // doc/model/shapes.md: A = 3 [ (sqrt3/2) d R2 + r^2 phi ], phi = atan2(sqrt3 R2 / 2, R2 / 2 -
    // d), d = alpha (2 - alpha) / (1 + alpha), r = 1 - d, R2 = d/2 + sqrt(r^2 - 3 d^2 / 4).
    for (double alpha : {0.1, 0.3, 0.5}) {
        Scene s;
        s.box(0, 5, 0, 5);
        const int shape = s.sim.shapes.add_trimer("t", alpha);
        const double size = 1.7;
        s.grain(shape, {2.5, 2.5}, size);
        Compute& c = add_compute(s, "xi", "compacity");
        const double d = alpha * (2 - alpha) / (1 + alpha), r = 1 - d;
        const double r2 = d / 2 + std::sqrt(r * r - 0.75 * d * d);
        const double phi = std::atan2(std::sqrt(3.0) * r2 / 2, r2 / 2 - d);
        const double area = 3 * (std::sqrt(3.0) / 2 * d * r2 + r * r * phi) * size * size;
        EXPECT_NEAR(c.scalar(), area / 25.0, 1e-10) << "alpha " << alpha;
        // The sum of the three discs overstates it by 38% at alpha = 0.3 (doc/model/shapes.md).
        if (alpha == 0.3) {
            EXPECT_NEAR(3 * std::numbers::pi * r * r * size * size / c.vector(2), 1.38, 0.01);
        }
    }
}

TEST(ComputeCompacity, SquareLatticeInFittedBoxIsPiOverFour) {
    Scene s;
    const int n = 6;
    const double r = 0.5;
    s.box(0, 2 * r * n, 0, 2 * r * n);
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) s.disc({r + 2 * r * i, r + 2 * r * j}, r);
    Compute& c = add_compute(s, "xi", "compacity");
    EXPECT_NEAR(c.scalar(), std::numbers::pi / 4, 1e-12);
    // A group holding half the grains sees half the solid.
    std::vector<int> half;
    for (int k = 0; k < n * n / 2; ++k) half.push_back(k);
    s.group("half", half);
    Compute& h = add_compute(s, "xih", "compacity", "", "half");
    EXPECT_NEAR(h.scalar(), std::numbers::pi / 8, 1e-12);
    // The box shrinks: same solid, smaller area.
    s.sim.box.wall[xhi].position = 2 * r * n * 0.8;
    ++s.sim.serial;
    EXPECT_NEAR(c.scalar(), std::numbers::pi / 4 / 0.8, 1e-12);
}

TEST(ComputeCompacity, RejectsArguments) {
    Scene s;
    s.box(0, 1, 0, 1);
    EXPECT_THROW(add_compute(s, "xi", "compacity", "bogus"), InputError);
}

} // namespace
} // namespace granula::test
