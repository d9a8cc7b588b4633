// compute stress: wall stresses and the Love-Weber tensor; the two agree in static equilibrium.
#include "support/Scene.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

namespace granula::test {
namespace {

Compute& add_stress(Scene& s, const std::string& args = "") {
    s.sim.add_compute(ComputeRegistry::instance().get("stress", "compute style")(
        s.sim, "sig", "all", words(args)));
    return *s.sim.find_compute("sig");
}

TEST(ComputeStress, SquareLatticeInARectangularBoxMatchesTheHandValues) {
    // nx columns by ny rows of discs of radius r, every neighbour pair and every disc-wall pair
    // overlapping by h: every contact carries F = kn h, and the lattice is in equilibrium.
    //   walls:       sigma_xx = ny F / H,  sigma_yy = nx F / W
    //   Love-Weber:  xx = ny F [(nx - 1) a + 2 (r - h/2)] / (W H) = ny F (W + h) / (W H)
    // (a = 2r - h the spacing; a wall point sits at mid-overlap, r - h/2 from the centre).
    Scene s;
    const int nx = 5, ny = 3;
    const double r = 0.5, h = 1e-3, kn = 1e5, a = 2 * r - h;
    const double W = 2 * (r - h) + (nx - 1) * a, H = 2 * (r - h) + (ny - 1) * a;
    s.box(0, W, 0, H);
    for (int i = 0; i < nx; ++i)
        for (int j = 0; j < ny; ++j) s.disc({r - h + a * i, r - h + a * j}, r);
    s.pair("kn 1e5 mu 0.5");
    s.integrator("verlet");
    s.dt(1e-4);
    Compute& c = add_stress(s);
    s.setup();
    const double F = kn * h;
    EXPECT_NEAR(c.vector(7), ny * F / H, 1e-9); // wall xx
    EXPECT_NEAR(c.vector(8), nx * F / W, 1e-9); // wall yy
    EXPECT_NEAR(c.vector(9), 0.0, 1e-9);        // wall xy
    EXPECT_NEAR(c.vector(1), nx * F / W, 1e-9); // sigma1 = vertical
    EXPECT_NEAR(c.vector(2), ny * F / H, 1e-9); // sigma3 = lateral
    EXPECT_NEAR(c.vector(11), ny * F * (W + h) / (W * H), 1e-9);
    EXPECT_NEAR(c.vector(12), nx * F * (H + h) / (W * H), 1e-9);
    EXPECT_NEAR(c.vector(13), 0.0, 1e-9);
    const double s1 = nx * F / W, s3 = ny * F / H;
    const double eta = (s1 - s3) / (s1 + s3);
    EXPECT_NEAR(c.vector(3), 0.5 * (s1 - s3), 1e-9);
    EXPECT_NEAR(c.vector(4), 0.5 * (s1 + s3), 1e-9);
    EXPECT_NEAR(c.vector(5), eta, 1e-12);
    EXPECT_NEAR(c.vector(6), std::asin(eta) * 180 / std::numbers::pi, 1e-10);
    EXPECT_NEAR(c.scalar(), eta, 1e-12);
}

TEST(ComputeStress, LoveWeberEqualsWallStressInAStaticPacking) {
    // 100 frictional discs of random radii on a jittered lattice, overlapping, relaxed inside
    // fixed frictionless walls until static: the sum over contacts of f (x) l equals the boundary
    // tensor.
    Scene s;
    const int n = 10;
    s.box(0, n, 0, n);
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> radius(0.47, 0.55), jitter(-0.02, 0.02);
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
            const double r = radius(rng);
            const double x = std::clamp(0.5 + i + jitter(rng), r * 0.9, n - r * 0.9);
            const double y = std::clamp(0.5 + j + jitter(rng), r * 0.9, n - r * 0.9);
            s.disc({x, y}, r);
        }
    s.pair("kn 1e5 mu 0.3 damping 0.7");
    s.wall_coeff("kn 1e5 mu 0 damping 0.7");
    s.integrator("verlet");
    s.fix("damp", "all", "damping", "local 0.5 viscous 2");
    s.dt(2e-4);
    Compute& c = add_stress(s);
    s.setup();
    s.step(20000);
    // Static: every grain's unbalanced force is negligible against the contact forces (a rattler
    // may still drift, carrying no force).
    double fn_mean = 0.0, f_max = 0.0;
    for (const auto& p : s.sim.contacts.points) fn_mean += p.fn;
    fn_mean /= static_cast<double>(s.sim.contacts.points.size());
    for (const Vec2& f : s.sim.grains.f) f_max = std::max(f_max, norm(f));
    ASSERT_LT(f_max, 1e-6 * fn_mean) << "the packing is not static";
    const double sxx = c.vector(7), syy = c.vector(8);
    ASSERT_GT(sxx, 10.0); // a loaded packing (about 1e3 N/m here)
    EXPECT_NEAR(c.vector(11) / sxx, 1.0, 0.01);
    EXPECT_NEAR(c.vector(12) / syy, 1.0, 0.01);
    EXPECT_LT(std::abs(c.vector(13)), 0.01 * sxx);
    EXPECT_LT(std::abs(c.vector(13) - c.vector(14)), 0.01 * sxx); // symmetric at equilibrium
    // Without the Love-Weber part the compute does not ask for contacts.
    const auto walls_only = ComputeRegistry::instance().get("stress", "compute style")(
        s.sim, "w", "all", words("love_weber no"));
    EXPECT_FALSE(walls_only->needs_contacts());
}

TEST(ComputeStress, RejectsBadArguments) {
    Scene s;
    s.box(0, 1, 0, 1);
    EXPECT_THROW(add_stress(s, "love_weber"), InputError);
    EXPECT_THROW(add_stress(s, "love_weber maybe"), InputError);
    EXPECT_THROW(add_stress(s, "points none"), InputError);
    EXPECT_THROW(add_stress(s, "walls yes"), InputError);
}

} // namespace
} // namespace granula::test
