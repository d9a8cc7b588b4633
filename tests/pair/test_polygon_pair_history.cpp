// pair_style polygon/shadow's per-pair records (styles/pair/polygon_pair_history.h): springs
// written in place, a third and fourth spring in the overflow list, records following their pairs
// through a neighbour rebuild, and, in a scene, forced rebuilds in the middle of sticking contacts
// that change nothing (no spring restarts, the same trajectory to the bit).
#include "styles/pair/polygon_pair_history.h"
#include "styles/pair/polygon_shadow.h"
#include "support/Scene.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

using namespace granula;

namespace {

Spring spring(std::uint32_t feature, double xi) {
    return Spring{feature, xi, Vec2{xi, -xi}};
}

void expect_springs(const Spring* got, int count, std::initializer_list<Spring> want) {
    ASSERT_EQ(count, static_cast<int>(want.size()));
    int k = 0;
    for (const Spring& w : want) {
        EXPECT_EQ(got[k].feature, w.feature) << "spring " << k;
        EXPECT_EQ(got[k].xi, w.xi) << "spring " << k;
        EXPECT_EQ(got[k].body_point.x, w.body_point.x) << "spring " << k;
        EXPECT_EQ(got[k].body_point.y, w.body_point.y) << "spring " << k;
        ++k;
    }
}

/// Writes `springs` as pair p's springs of this step.
void write(PolygonPairHistory& h, std::size_t p, std::initializer_list<Spring> springs) {
    PolygonPairHistory::clear_springs(h[p]);
    for (const Spring& s : springs) h.append(p, h[p], s);
}

} // namespace

TEST(PolygonPairHistory, ThirdAndFourthSpringsGoToTheOverflowAndComeBackInOrder) {
    PolygonPairHistory h;
    h.resize(3);
    h.begin_step();
    write(h, 0, {spring(1, 0.1)});
    write(h, 1, {spring(2, 0.2), spring(3, 0.3), spring(4, 0.4), spring(5, 0.5)});
    write(h, 2, {spring(6, 0.6), spring(7, 0.7), spring(8, 0.8)});
    EXPECT_EQ(h.size(), 8u);
    Spring got[PolygonPairHistory::max_springs];
    expect_springs(got, h.current(1, got),
                   {spring(2, 0.2), spring(3, 0.3), spring(4, 0.4), spring(5, 0.5)});
    expect_springs(got, h.current(2, got), {spring(6, 0.6), spring(7, 0.7), spring(8, 0.8)});

    // Next step: last step's springs are readable until the pair is rewritten, overflow included.
    h.begin_step();
    expect_springs(got, h.previous(2, got), {spring(6, 0.6), spring(7, 0.7), spring(8, 0.8)});
    write(h, 0, {});
    write(h, 1, {spring(3, -0.3)});
    expect_springs(got, h.previous(2, got), {spring(6, 0.6), spring(7, 0.7), spring(8, 0.8)});
    write(h, 2, {spring(8, 0.9), spring(6, 1.0), spring(9, 1.1)});
    EXPECT_EQ(h.size(), 4u);
    EXPECT_EQ(h.current(0, got), 0);
    expect_springs(got, h.current(1, got), {spring(3, -0.3)});
    expect_springs(got, h.current(2, got), {spring(8, 0.9), spring(6, 1.0), spring(9, 1.1)});
}

TEST(PolygonPairHistory, RemapCarriesStateSpringsAndOverflowToTheNewSlots) {
    PolygonPairHistory h;
    h.resize(3);
    h.begin_step();
    write(h, 0, {spring(1, 0.1), spring(2, 0.2)});
    write(h, 1, {});
    write(h, 2, {spring(3, 0.3), spring(4, 0.4), spring(5, 0.5)});
    h[0].shadow.ref_body = 1;
    h[0].shadow.ref_edge = 4;
    h[1].shadow.sep_body = 0;
    h[2].shadow.ref_body = 0;
    h[2].shadow.ref_edge = 2;

    // New list: a new pair first, then old pair 2, old pair 0; old pair 1 is gone.
    h.remap({-1, 2, 0});
    ASSERT_EQ(h.pairs(), 3u);
    EXPECT_EQ(h.size(), 5u);
    EXPECT_EQ(h[0].shadow.ref_body, -1);
    EXPECT_EQ(h[0].shadow.sep_body, -1);
    EXPECT_EQ(h[0].springs, 0);
    EXPECT_EQ(h[1].shadow.ref_body, 0);
    EXPECT_EQ(h[1].shadow.ref_edge, 2);
    EXPECT_EQ(h[2].shadow.ref_body, 1);
    EXPECT_EQ(h[2].shadow.ref_edge, 4);
    Spring got[PolygonPairHistory::max_springs];
    h.begin_step();
    EXPECT_EQ(h.previous(0, got), 0);
    expect_springs(got, h.previous(1, got), {spring(3, 0.3), spring(4, 0.4), spring(5, 0.5)});
    expect_springs(got, h.previous(2, got), {spring(1, 0.1), spring(2, 0.2)});
}

TEST(PolygonPairHistory, DroppingSpringsKeepsTheNarrowPhaseState) {
    PolygonPairHistory h;
    h.resize(2);
    h.begin_step();
    write(h, 1, {spring(1, 0.1), spring(2, 0.2), spring(3, 0.3)});
    h[1].shadow.ref_body = 1;
    h[1].shadow.ref_edge = 3;
    h.drop_springs();
    EXPECT_EQ(h.size(), 0u);
    Spring got[PolygonPairHistory::max_springs];
    EXPECT_EQ(h.current(1, got), 0);
    EXPECT_EQ(h[1].shadow.ref_body, 1);
    EXPECT_EQ(h[1].shadow.ref_edge, 3);
    h.resize(2); // same count: kept
    EXPECT_EQ(h[1].shadow.ref_edge, 3);
    h.resize(3); // another count without a remap: nothing survives
    EXPECT_EQ(h[1].shadow.ref_body, -1);
}

namespace {

constexpr double pi = std::numbers::pi;

struct PolygonScene : test::Scene {
    PolygonScene() {
        pair_style("polygon/shadow");
        pair("kn 1e5 mu 0.5 damping 0.3");
    }
    PolygonShadowPair& poly() { return dynamic_cast<PolygonShadowPair&>(*sim.pair); }
};

/// Four hexagons piled on a floor, pushed sideways by a tilted gravity; `rebuild_every` > 0
/// forces a neighbour rebuild that often.
struct Pile {
    PolygonScene s;
    explicit Pile(int rebuild_every, int steps) {
        s.box(-10, 10, 0, 20);
        s.walls_only({ylo});
        const int shape = s.hexagon_shape(0.3);
        s.grain(shape, {-1.0, 0.75}, 1.0, pi / 2);
        s.grain(shape, {1.0, 0.8}, 1.0, pi / 2 + 0.05);
        s.grain(shape, {0.0, 2.8}, 1.0, 0.4);
        s.grain(shape, {2.2, 2.6}, 0.8, 0.1);
        s.integrator("verlet");
        s.gravity(1.0, 0.05, -1.0);
        s.dt(2e-4);
        s.setup();
        for (int k = 0; k < steps; ++k) {
            if (rebuild_every > 0 && k % rebuild_every == 0) s.sim.neighbors.invalidate();
            s.step();
        }
    }
};

} // namespace

// The records follow their pairs through each rebuild: had a spring been lost, it would restart
// from zero (springs_created grows) and the trajectory would part from the undisturbed one.
TEST(PolygonPairHistory, ForcedRebuildsDuringSlowSlidingChangeNothing) {
    const int steps = 20000; // the top grain lands at about 10000
    Pile plain(0, steps), rebuilt(7, steps);
    ASSERT_GT(rebuilt.s.sim.neighbors.builds, plain.s.sim.neighbors.builds + 100);
    // Three grains flat on the floor (2 points each) and the top one on the two below.
    ASSERT_GE(plain.s.poly().spring_count(), 8u);
    EXPECT_EQ(rebuilt.s.poly().springs_created(), plain.s.poly().springs_created());
    EXPECT_EQ(rebuilt.s.poly().spring_count(), plain.s.poly().spring_count());
    const Grains &a = plain.s.sim.grains, &b = rebuilt.s.sim.grains;
    for (std::size_t i = 0; i < a.count(); ++i) {
        EXPECT_EQ(a.x[i].x, b.x[i].x) << i;
        EXPECT_EQ(a.x[i].y, b.x[i].y) << i;
        EXPECT_EQ(a.theta[i], b.theta[i]) << i;
        EXPECT_EQ(a.omega[i], b.omega[i]) << i;
    }
}
