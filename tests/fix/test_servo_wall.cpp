// fix servo/wall: from a loose sample, the four walls close in and their stresses reach the target
// within 1%, then stay within 1% over a long hold; for discs and clumps, at kappa = k_n / S = 1000
// and 10000. Bad input is an error naming the offending word.
//
// What is measured: the stress of each wall averaged over the last W = 1000 steps (a moving
// window, about 30 contact times sqrt(<m>/k_n)), as a user reads it from `fix ave/time`. The
// instantaneous DEM wall stress fluctuates step to step with the grains' vibrations; the 1% applies
// to the window mean of every wall, at every step of the hold. The walls are frictionless
// (`pair_coeff * wall mu 0`): a frictional wall carries shear, and the grains' force balance then
// no longer makes opposite walls carry equal stresses, so no servo could hold all four at S. The
// packing must end static: translational kinetic energy of its force-bearing grains far below the
// elastic energy it stores.
#include "styles/compute/coordination.h"
#include "tests/fix/ProtocolDeck.h"

#include <gtest/gtest.h>

#include <array>
#include <vector>

namespace granula::test {
namespace {

constexpr int window = 1000; ///< steps of the moving mean of each wall's stress

/// Moving means of the four wall stresses over the last `window` steps.
struct WallMeans {
    std::vector<std::array<double, 4>> ring = std::vector<std::array<double, 4>>(window);
    std::array<double, 4> sum{};
    long long n = 0;
    void add(const Box& b) {
        std::array<double, 4>& slot = ring[static_cast<std::size_t>(n % window)];
        for (int s = 0; s < 4; ++s) {
            if (n >= window) sum[s] -= slot[s];
            slot[s] = b.stress(s);
            sum[s] += slot[s];
        }
        ++n;
    }
    bool full() const { return n >= window; }
    /// Largest relative deviation of the four window means from `target` (1 before a full window).
    double worst_error(double target) const {
        if (!full()) return 1.0;
        double e = 0.0;
        for (int s = 0; s < 4; ++s) e = std::max(e, std::abs(sum[s] / window - target) / target);
        return e;
    }
};

struct ServoResult {
    long long steps_to_target = -1; ///< -1: never within 1%
    double worst_hold_error = 1.0;  ///< largest relative error of a wall's window mean in the hold
    double worst_instant = 1.0;     ///< same for the instantaneous stresses (reported only)
    long long worst_at = -1;        ///< hold step of the worst error
    /// The worst error once the window holds no step from before the reach (the margin: at the
    /// reach the error is just below 1% by definition).
    double worst_after_first_window = 1.0;
    double ke_ratio_end =
        1.0; ///< backbone translational kinetic energy / (S^2 A / k_n), at the end
    double rattler_ratio_end = 1.0; ///< same for the rattlers (reported only)
    double spin_ratio_end = 1.0;    ///< rotational kinetic energy / (S^2 A / k_n) (reported only)
};

ServoResult servo(const std::string& shape, double kn, double target, long long max_steps,
                  long long hold) {
    ProtocolDeck d;
    d.loose_sample(150, shape, kn, 0.3);
    d.run("pair_coeff * wall mu 0");
    d.run(fmt::format("fix servo all servo/wall xlo xhi ylo yhi stress {:.17g}", target));
    d.run("run 0");
    Simulation& sim = d.sim();
    ServoResult r;
    WallMeans means;
    for (long long k = 0; k < max_steps; ++k) {
        sim.step_once();
        means.add(sim.box);
        if (means.worst_error(target) < 0.01) {
            r.steps_to_target = k + 1;
            break;
        }
    }
    if (r.steps_to_target < 0) return r;
    r.worst_hold_error = 0.0;
    r.worst_instant = 0.0;
    r.worst_after_first_window = 0.0;
    for (long long k = 0; k < hold; ++k) {
        sim.step_once();
        means.add(sim.box);
        const double e = means.worst_error(target);
        if (k >= window) r.worst_after_first_window = std::max(r.worst_after_first_window, e);
        if (e > r.worst_hold_error) {
            r.worst_hold_error = e;
            r.worst_at = k + 1;
        }
        r.worst_instant = std::max(r.worst_instant, d.worst_wall_error(target));
    }
    // The elastic energy stored at the target is of order S^2 A / k_n: the hold must end far
    // below it in translational kinetic energy of the force-bearing grains, i.e. the packing is
    // static, not vibrating around the target. Rattlers (grains left with fewer than two
    // compressive contacts, walls included, by compute coordination) are left out and reported:
    // they carry no load, no wall reaches them, and they keep the speed the approach gave them
    // until they hit their cage (their energy falls in steps, at those collisions). Rotation is
    // reported only, for the same reason.
    d.run("compute backbone all coordination walls yes");
    d.run("run 1");
    auto* z = dynamic_cast<CoordinationCompute*>(sim.find_compute("backbone"));
    if (z == nullptr) return r;
    const std::vector<std::uint8_t>& rattler = z->rattler_flags();
    const Grains& g = sim.grains;
    double translation = 0.0, loose = 0.0, rotation = 0.0;
    for (std::size_t i = 0; i < g.count(); ++i) {
        const double e = 0.5 * g.mass[i] * norm2(g.v[i]);
        (rattler[i] ? loose : translation) += e;
        rotation += 0.5 * g.inertia[i] * g.omega[i] * g.omega[i];
    }
    const double scale = target * target * sim.box.area() / kn;
    r.ke_ratio_end = translation / scale;
    r.rattler_ratio_end = loose / scale;
    r.spin_ratio_end = rotation / scale;
    return r;
}

void expect_servo(const std::string& shape, double kn) {
    const double target = 1e3; // N/m
    // The approach runs at the same inertial number at both stiffnesses (default vmax), so the
    // stiffer grains take about sqrt(10) times as many steps: budget 3e6.
    const ServoResult r = servo(shape, kn, target, 3000000, 40000);
    ASSERT_GT(r.steps_to_target, 0) << shape << " kn " << kn << ": walls never reached the target";
    EXPECT_LT(r.worst_hold_error, 0.01) << shape << " kn " << kn;
    EXPECT_LT(r.worst_after_first_window, 0.01) << shape << " kn " << kn;
    EXPECT_LT(r.ke_ratio_end, 1e-3) << shape << " kn " << kn;
    std::printf("  [%s kn %.0e] target reached in %lld steps, worst hold error %.3g (window mean, "
                "hold step %lld), %.3g after the first window, %.3g (instantaneous), ke ratio %.3g "
                "backbone translation, %.3g "
                "rattlers, %.3g rotation\n",
                shape.c_str(), kn, r.steps_to_target, r.worst_hold_error, r.worst_at,
                r.worst_after_first_window, r.worst_instant, r.ke_ratio_end, r.rattler_ratio_end,
                r.spin_ratio_end);
}

TEST(FixServoWall, DiscsReachAndHoldTheTargetAtKappa1000) {
    expect_servo("disc", 1e6);
}
TEST(FixServoWall, DiscsReachAndHoldTheTargetAtKappa10000) {
    expect_servo("disc", 1e7);
}
TEST(FixServoWall, ClumpsReachAndHoldTheTargetAtKappa1000) {
    expect_servo("clump alpha 0.3", 1e6);
}
TEST(FixServoWall, ClumpsReachAndHoldTheTargetAtKappa10000) {
    expect_servo("clump alpha 0.3", 1e7);
}

TEST(FixServoWall, BadInputNamesTheWord) {
    ProtocolDeck d;
    d.loose_sample(10, "disc", 1e6, 0.0, 0.3, 0.3);
    EXPECT_NE(d.error("fix s all servo/wall xmid stress 10").find("xmid"), std::string::npos);
    EXPECT_NE(d.error("fix s all servo/wall xlo xlo stress 10").find("xlo"), std::string::npos);
    EXPECT_NE(d.error("fix s all servo/wall xlo stress 10 speed 1").find("speed"),
              std::string::npos);
    EXPECT_NE(d.error("fix s all servo/wall xlo stress 10 gain 2").find("gain"), std::string::npos);
    EXPECT_NE(d.error("fix s all servo/wall xlo stress 10 integral -1").find("integral"),
              std::string::npos);
    // g (2 + b) < 2 is the stability bound: at g = 1 no integral is stable, at g = 0.5 b < 2.
    EXPECT_NE(d.error("fix s all servo/wall xlo stress 10 gain 1 integral 0.1").find("integral"),
              std::string::npos);
    EXPECT_NE(d.error("fix s all servo/wall xlo stress 10 integral 2").find("integral"),
              std::string::npos);
    EXPECT_EQ(d.error("fix s all servo/wall xlo stress 10 integral 1.9"), "no error");
    EXPECT_NE(d.error("fix s all servo/wall xlo stress 10 vmax 0").find("vmax"), std::string::npos);
}

} // namespace
} // namespace granula::test
