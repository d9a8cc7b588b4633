// pair_style polygon/shadow: force and torque continuous through CE -> EE -> CE
// (doc/model/polygon-contact.md), through the whole pair style (world-frame refresh, narrow phase,
// point law).
//
// What to expect, derived from doc/model/polygon-contact.md before measuring. A hexagon is held
// at a fixed centre and turned through the position where one of its edges is parallel to the
// edge it presses on (a wall, or another hexagon's edge). Each end of the common segment is a
// vertex against an edge, with h its depth; the per-edge force of a point is kn h along that
// edge's normal. Turning by dphi moves a vertex by at most R dphi and turns a grain's normals by
// dphi, so between two samples each of the (at most two) points changes its force by at most
// kn R dphi + F dphi: the force is a continuous, piecewise smooth function of phi. The second
// point of EE is born where its h crosses 0, so there is no jump at CE -> EE or EE -> CE either;
// the largest jump between consecutive samples is then (slope) x dphi and halves when the sweep
// step is halved. A point born at h > 0 (LMGC90's mid-line rule ported to MD, or a second point
// added or dropped by an angular tolerance) would give a jump of kn h that does not shrink with
// the step: the ratio of the largest jumps of two sweeps would fall towards 1.
//
// The sweeps are narrow (a few times the EE range |phi| < 2 h0 / L) so that the transitions, not
// the smooth CE flanks, decide the largest jump: a kink is invisible to it, a step is not.
//
// Common-normal variant (normal common, Mode A). Against a wall the wall's edge is always the
// reference and its normal is the only one, so both variants are the same function (asserted
// bit for bit). Between two hexagons Mode A puts both points along the reference normal; its
// points are also born at h = 0 and the reference passes from one grain to the other only where
// the two edges are parallel to within the hysteresis (1e-6 of an edge), where the two normals
// agree: so Mode A is continuous too (asserted with the same criterion). Its defect is elsewhere:
// at a crossed-corner clipped end its force is not the gradient of kn h^2/2 (energy is not
// conserved, test_polygon_contact.cpp and tests/geometry), not a jump.
#include "styles/pair/polygon_shadow.h"
#include "support/Scene.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

using namespace granula;

namespace {

constexpr double pi = std::numbers::pi;
const double regular_alpha = 1.0 - std::sqrt(3.0) / 2.0;
constexpr double kn = 1e5, h0 = 1e-3;

struct Sweep {
    double df = 0.0, dtau = 0.0; ///< largest change between consecutive samples
    double max_fy = 0.0;         ///< largest normal load seen
    double worst_analytic = 0.0; ///< wall: largest |F - kn sum max(0, depth)| / (kn h0)
    int ce = 0, ee = 0;          ///< samples with one / two points
    long long switches = 0;      ///< reference switches (grain-grain)
    std::vector<Vec2> f;         ///< force on the turning grain at each sample
    std::vector<double> tau;     ///< its torque
};

struct Scene : test::Scene {
    explicit Scene(const std::string& normal) {
        pair_style("polygon/shadow");
        pair("kn 1e5 mu 0 damping 0 normal " + normal);
    }
    PolygonShadowPair& poly() { return dynamic_cast<PolygonShadowPair&>(*sim.pair); }
    /// World vertex k of shape `shape` at unit size, angle theta, centre c.
    Vec2 vertex(int shape, int k, double theta, Vec2 c) const {
        const ShapeInfo& s = sim.shapes[shape];
        return c + rotate(sim.shapes.vertex[s.first + k], std::cos(theta), std::sin(theta));
    }
    double lowest(int shape, double theta) const {
        double y = 1e300;
        for (int k = 0; k < sim.shapes[shape].count; ++k)
            y = std::min(y, vertex(shape, k, theta, {}).y);
        return y;
    }
};

/// Turns grain `row` (centre fixed) from flat - range to flat + range in `steps` samples and
/// records the force and torque the pair style puts on it. No integrator: nothing else moves.
Sweep run_sweep(Scene& s, int row, double flat, double range, int steps, bool wall) {
    Sweep out;
    s.record_contacts();
    s.dt(1e-4);
    s.setup();
    Grains& g = s.sim.grains;
    const int shape = g.shape[row];
    const long long switches0 = s.poly().reference_switches();
    for (int k = 0; k <= steps; ++k) {
        g.theta[row] = flat - range + 2.0 * range * k / steps;
        s.step();
        const Vec2 f = g.f[row];
        const double tau = g.torque[row];
        int points = 0;
        for (const ContactPoint& p : s.sim.contacts.points) points += p.overlap > 0 ? 1 : 0;
        out.ce += points == 1 ? 1 : 0;
        out.ee += points == 2 ? 1 : 0;
        if (wall) { // the wall pushes every vertex behind it up by kn x its depth
            double fy = 0.0;
            for (int v = 0; v < s.sim.shapes[shape].count; ++v)
                fy += kn * std::max(0.0, -s.vertex(shape, v, g.theta[row], g.x[row]).y);
            out.worst_analytic =
                std::max(out.worst_analytic, std::hypot(f.x, f.y - fy) / (kn * h0));
        }
        if (k > 0) {
            out.df = std::max(out.df, norm(f - out.f.back()));
            out.dtau = std::max(out.dtau, std::abs(tau - out.tau.back()));
        }
        out.max_fy = std::max(out.max_fy, std::abs(f.y));
        out.f.push_back(f);
        out.tau.push_back(tau);
    }
    out.switches = s.poly().reference_switches() - switches0;
    return out;
}

/// A hexagon held with its centre at (apothem - h0) above the floor wall, turned through flat.
Sweep wall_sweep(double alpha, const std::string& normal, int steps, double range) {
    Scene s(normal);
    s.box(-5, 5, 0, 10);
    s.walls_only({ylo});
    const int shape = s.hexagon_shape(alpha);
    const double flat = pi / 2; // a long edge down (the 3-fold shapes and the regular one)
    const int row = s.grain(shape, {0.3, -s.lowest(shape, flat) - h0}, 1.0, flat);
    return run_sweep(s, row, flat, range, steps, true);
}

/// Two regular hexagons, centres sqrt(3) - h0 apart and offset sideways by 0.1 (one end of the
/// common segment is then a clipped end), the top one turned through the parallel position: the
/// reference edge passes from one grain to the other there. The reference follows the tilt, so
/// on either side the end that lifts is the clipped end (a reference vertex on the incident
/// edge): this sweep checks that branch of the clipping, the wall sweep the other one.
Sweep stack_sweep(const std::string& normal, int steps, double range) {
    Scene s(normal);
    s.box(-10, 10, -10, 10, false);
    const int shape = s.hexagon_shape(regular_alpha);
    const double flat = pi / 2;
    s.grain(shape, {0, 0}, 1.0, flat);
    const int top = s.grain(shape, {0.1, std::sqrt(3.0) - h0}, 1.0, flat);
    return run_sweep(s, top, flat, range, steps, false);
}

/// Largest jumps of three sweeps with halved steps must halve (ratio ~2; a jump gives ~1) and
/// stay below the bound of the header: 2 points x (kn R + F) dphi for the force, and for the
/// torque 2 points x (kn R + F) R dphi plus the lever turning under each force, F R dphi.
template <class Run> void expect_continuous(Run run, double range, const char* what) {
    const int steps[3] = {200, 400, 800};
    Sweep s[3];
    for (int k = 0; k < 3; ++k) s[k] = run(steps[k], range);
    for (int k = 0; k < 3; ++k) {
        const double dphi = 2.0 * range / steps[k], R = 1.0, F = s[k].max_fy;
        EXPECT_GT(s[k].ce, steps[k] / 10) << what;
        EXPECT_GT(s[k].ee, steps[k] / 10) << what;
        EXPECT_LT(s[k].df, 2.0 * (kn * R + F) * dphi) << what << " steps " << steps[k];
        EXPECT_LT(s[k].dtau, 3.0 * (kn * R + F) * R * dphi) << what << " steps " << steps[k];
    }
    for (int k = 0; k < 2; ++k) {
        EXPECT_GT(s[k].df / s[k + 1].df, 1.8)
            << what << ": force jump " << s[k].df << " -> " << s[k + 1].df;
        EXPECT_GT(s[k].dtau / s[k + 1].dtau, 1.8)
            << what << ": torque jump " << s[k].dtau << " -> " << s[k + 1].dtau;
    }
}

} // namespace

// A hexagon on a wall (regular, and the study's alpha 0.3): EE for |phi| < 2 h0 / L, CE outside;
// the sweep covers 3x that range. The force equals kn x (sum of the vertices' depths) at every
// sample, and its largest jump halves with the step.
TEST(PolygonShadowContinuity, HexagonRockedOnAWallHasContinuousForceAndTorque) {
    for (double alpha : {regular_alpha, 0.3}) {
        // Long edge: 2 sin(60 deg - beta) with beta = 60 deg - acos(1 - alpha)
        // (doc/model/shapes.md).
        const double beta = pi / 3 - std::acos(1.0 - alpha);
        const double L = 2.0 * std::sin(pi / 3 - beta), range = 3.0 * 2.0 * h0 / L;
        const Sweep fine = wall_sweep(alpha, "edge", 800, range);
        EXPECT_LT(fine.worst_analytic, 1e-9) << "alpha " << alpha;
        expect_continuous([&](int n, double r) { return wall_sweep(alpha, "edge", n, r); }, range,
                          alpha == 0.3 ? "wall, alpha 0.3" : "wall, regular");
        // The wall's normal is the only normal: the common-normal variant is the same function.
        const Sweep common = wall_sweep(alpha, "common", 800, range);
        ASSERT_EQ(common.f.size(), fine.f.size());
        for (std::size_t k = 0; k < fine.f.size(); ++k) {
            EXPECT_EQ(common.f[k].x, fine.f[k].x);
            EXPECT_EQ(common.f[k].y, fine.f[k].y);
            EXPECT_EQ(common.tau[k], fine.tau[k]);
        }
    }
}

// A hexagon turned on another through the parallel position: CE -> EE -> CE and a reference
// switch (from the top grain's edge to the bottom one's) in the middle of EE.
TEST(PolygonShadowContinuity, HexagonRockedOnAHexagonHasContinuousForceAndTorque) {
    const double range = 3.0 * 2.0 * h0; // regular hexagon: L = 1
    for (const char* normal : {"edge", "common"}) {
        const Sweep one = stack_sweep(normal, 400, range);
        EXPECT_GE(one.switches, 1) << normal;
        expect_continuous([&](int n, double r) { return stack_sweep(normal, n, r); }, range,
                          normal);
    }
}
