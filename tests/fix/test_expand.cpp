// fix expand: sizes grow by exactly (1 + R N dt) every N steps, mass as size^2 and moment of
// inertia as size^4 (the shape's own area and polar moment); growth stops on the first step the
// mean wall stress reaches the target, the run ends there, and the overlaps stay bounded.
#include "tests/fix/ProtocolDeck.h"
#include "tests/support/Scene.h"

#include <gtest/gtest.h>

namespace granula::test {
namespace {

TEST(FixExpand, SizeMassAndInertiaScaleAsSSquaredAndSToTheFourth) {
    Scene s;
    s.box(-50, 50, -50, 50);
    s.pair("kn 1e6 mu 0.5 damping 0.1");
    const int clump_shape = s.sim.shapes.add_trimer("clump_0.3", 0.3);
    const int a = s.disc({-10, 0}, 1.0, 2.0, {0.1, 0.0}, 0.5);
    const int b = s.grain(clump_shape, {10, 0}, 2.0, 0.3, 3.0, {0.0, -0.1}, 0.2);
    s.integrator("verlet");
    const double rate = 2.0, dt = 1e-3;
    s.fix("grow", "all", "expand", "rate 2 target 1e9 every 5");
    s.dt(dt);
    const Grains& g = s.sim.grains;
    const double size0[2] = {g.size[a], g.size[b]}, mass0[2] = {g.mass[a], g.mass[b]},
                 inertia0[2] = {g.inertia[a], g.inertia[b]};
    s.setup();
    s.step(103); // growth on steps 5, 10, ..., 100: 20 times
    const double f = std::pow(1.0 + rate * 5 * dt, 20);
    const int rows[2] = {a, b};
    for (int k = 0; k < 2; ++k) {
        const int i = rows[k];
        EXPECT_NEAR(g.size[i], size0[k] * f, 1e-13 * size0[k]);
        EXPECT_NEAR(g.mass[i], mass0[k] * f * f, 1e-12 * mass0[k]);
        EXPECT_NEAR(g.inertia[i], inertia0[k] * f * f * f * f, 1e-12 * inertia0[k]);
    }
    // The unit shape's own area and polar moment, times density: the clump's union, not its discs.
    const ShapeInfo& c = s.sim.shapes[clump_shape];
    EXPECT_NEAR(g.mass[b], 3.0 * c.area * g.size[b] * g.size[b], 1e-12 * g.mass[b]);
    Fix* grow = s.sim.find_fix("grow");
    EXPECT_NEAR(*grow->scalar(), f, 1e-13);
    EXPECT_DOUBLE_EQ(grow->vector(2), 0.0); // target not reached
}

TEST(FixExpand, StopsOnTheFirstStepAtTheTargetWithBoundedOverlaps) {
    ProtocolDeck d;
    const double kn = 1e6, target = 500.0;
    d.loose_sample(150, "disc", kn);
    // The recommended quasi-static rate (doc/styles/fix/expand.md): R dt = 0.05 S / k_n.
    const double rate = 0.05 * target / kn / d.sim().dt;
    d.run(fmt::format("fix grow all expand rate {:.17g} target {:.17g}", rate, target));
    d.run("run 0");
    Simulation& sim = d.sim();
    Fix* grow = sim.find_fix("grow");
    auto mean_stress = [&] {
        double sum = 0.0;
        for (int s = 0; s < 4; ++s) sum += sim.box.stress(s);
        return 0.25 * sum;
    };
    long long stop_step = -1;
    for (long long k = 0; k < 200000 && stop_step < 0; ++k) {
        sim.step_once();
        if (grow->vector(2) == 1.0) {
            stop_step = sim.step;
            EXPECT_GE(mean_stress(), target);
            EXPECT_TRUE(sim.stop_requested);
        } else {
            ASSERT_LT(mean_stress(), target) << "step " << sim.step << ": target passed silently";
        }
    }
    ASSERT_GT(stop_step, 0) << "the expansion never reached the target";
    // Quasi-static: the largest overlap stays a small multiple of the mean one at the target.
    // A contact carries about S <d>, an overlap h ~ S <d> / k_n; relative to the smaller radius
    // (what max_relative_overlap measures, r_min >= <d>/6 here) that is at most 6 S / k_n.
    // 50 S / k_n allows force chains carrying ~8 times the mean force, not an expansion
    // outrunning the packing.
    EXPECT_LT(sim.pair->max_relative_overlap(), 50.0 * target / kn);
    std::printf("  stopped at step %lld, factor %.4f, max relative overlap %.3g (S/kn = %.3g)\n",
                stop_step, *grow->scalar(), sim.pair->max_relative_overlap(), target / kn);
    // After the stop the sizes stay put, and the deck's `run` ends at once on the stop.
    const double size0 = sim.grains.size[0];
    sim.step_once();
    sim.step_once();
    EXPECT_EQ(sim.grains.size[0], size0);
}

TEST(FixExpand, ARunEndsWhereTheTargetIsReached) {
    ProtocolDeck d;
    d.loose_sample(60, "clump alpha 0.3", 1e6);
    d.run("fix grow all expand rate $(0.05*500/1e6/dt) target 500");
    d.run("run 1000000");
    EXPECT_LT(d.sim().step, 1000000);
    EXPECT_DOUBLE_EQ(d.value("f_grow[3]"), 1.0);
    EXPECT_GE(d.value("f_grow[2]"), 500.0);
}

TEST(FixExpand, BadInputNamesTheWord) {
    ProtocolDeck d;
    d.loose_sample(10, "disc", 1e6, 0.0, 0.3, 0.3);
    EXPECT_NE(d.error("fix g all expand rate 1").find("target"), std::string::npos);
    EXPECT_NE(d.error("fix g all expand rate -1 target 5").find("rate"), std::string::npos);
    EXPECT_NE(d.error("fix g all expand rate 1 target 5 speed 3").find("speed"), std::string::npos);
    EXPECT_NE(d.error("fix g all expand rate 1 target 5 every 0").find("every"), std::string::npos);
}

} // namespace
} // namespace granula::test
