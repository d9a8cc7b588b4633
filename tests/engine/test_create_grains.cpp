// create_grains (the study's sample, doc/model/shapes.md): same seed = identical sample; ex-circle
// areas uniform on [pi Rm^2, 9 pi Rm^2] (mean, standard deviation and a Kolmogorov-Smirnov test
// with tolerances from the sample size); no two grains overlap and every grain is inside the walls;
// alpha = 0 gives discs; bad input is an InputError naming the word.
#include "core/Error.h"
#include "input/Interpreter.h"
#include "output/Output.h"
#include "run/Simulation.h"
#include "support/Deck.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <numbers>

namespace granula {
namespace {

constexpr double pi = std::numbers::pi;

using test::Deck;

std::unique_ptr<Deck> sample(int n, double alpha, long long seed, double L = 2.5) {
    auto d = std::make_unique<Deck>();
    d->run("region box block 0 " + std::to_string(L) + " 0 " + std::to_string(L));
    d->run("create_box box");
    d->run("create_grains " + std::to_string(n) + " shape clump alpha " + std::to_string(alpha) +
           " radius 0.01 density 2600 seed " + std::to_string(seed));
    return d;
}

TEST(CreateGrains, SameSeedSameSampleOtherSeedOtherSample) {
    auto a = sample(500, 0.3, 42, 1.2), b = sample(500, 0.3, 42, 1.2),
         c = sample(500, 0.3, 43, 1.2);
    const Grains &ga = a->sim().grains, &gb = b->sim().grains, &gc = c->sim().grains;
    ASSERT_EQ(ga.count(), 500u);
    ASSERT_EQ(gb.count(), 500u);
    for (std::size_t i = 0; i < ga.count(); ++i) { // bitwise equal, not merely close
        EXPECT_EQ(ga.x[i].x, gb.x[i].x);
        EXPECT_EQ(ga.x[i].y, gb.x[i].y);
        EXPECT_EQ(ga.theta[i], gb.theta[i]);
        EXPECT_EQ(ga.size[i], gb.size[i]);
        EXPECT_EQ(ga.mass[i], gb.mass[i]);
        EXPECT_EQ(ga.tag[i], gb.tag[i]);
    }
    int same = 0;
    for (std::size_t i = 0; i < ga.count(); ++i) same += ga.x[i].x == gc.x[i].x ? 1 : 0;
    EXPECT_LT(same, 5);
}

TEST(CreateGrains, ExCircleAreasAreUniformBetweenPiRm2And9PiRm2) {
    const int n = 2000;
    auto d = sample(n, 0.3, 7);
    const Grains& g = d->sim().grains;
    ASSERT_EQ(g.count(), static_cast<std::size_t>(n));
    const double rm = 0.01;
    // u = (A / (pi Rm^2) - 1) / 8 must be uniform on [0, 1).
    std::vector<double> u;
    double sum = 0, sum2 = 0;
    for (std::size_t i = 0; i < g.count(); ++i) {
        const double area = pi * g.size[i] * g.size[i]; // ex-circle radius = size (unit shapes)
        EXPECT_GE(area, pi * rm * rm * (1 - 1e-12));
        EXPECT_LT(area, 9 * pi * rm * rm);
        u.push_back((area / (pi * rm * rm) - 1.0) / 8.0);
        sum += area;
        sum2 += area * area;
    }
    const double mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
    const double exact_mean = 5 * pi * rm * rm, exact_sd = 8 * pi * rm * rm / std::sqrt(12.0);
    EXPECT_NEAR(mean, exact_mean, 4.0 * exact_sd / std::sqrt(n)); // 4 sigma of the mean
    // sd of the sample sd of a uniform law ~ sd * sqrt(0.8 / 4 / n) (kurtosis 1.8): 4 sigma.
    EXPECT_NEAR(sd, exact_sd, 4.0 * exact_sd * std::sqrt(0.2 / n));
    // Kolmogorov-Smirnov against U(0,1): D_n > 1.95 / sqrt(n) has probability 0.001.
    std::sort(u.begin(), u.end());
    double D = 0.0;
    for (int k = 0; k < n; ++k)
        D = std::max({D, (k + 1.0) / n - u[k], u[k] - static_cast<double>(k) / n});
    EXPECT_LT(D, 1.95 / std::sqrt(n));
    // The same test rejects the other reading of "uniform by volume" (p(R) ~ 1/R^2,
    // doc/model/shapes.md) for this sample size: the mean area would be 3 pi Rm^2, 20 sigma away.
    EXPECT_GT(std::abs(mean - 3 * pi * rm * rm), 10.0 * exact_sd / std::sqrt(n));
}

TEST(CreateGrains, NoOverlapsAndInsideTheBox) {
    auto d = sample(1500, 0.4, 3, 2.0);
    const Simulation& sim = d->sim();
    const Grains& g = sim.grains;
    const Shapes& shapes = sim.shapes;
    // Member discs in the world frame; any overlap between grains is an error.
    std::vector<Vec2> mx;
    std::vector<double> mr;
    std::vector<int> owner;
    for (std::size_t i = 0; i < g.count(); ++i) {
        const ShapeInfo& s = shapes[static_cast<std::size_t>(g.shape[i])];
        EXPECT_EQ(s.kind, ShapeKind::clump);
        EXPECT_NEAR(s.alpha, 0.4, 1e-12);
        const double c = std::cos(g.theta[i]), sn = std::sin(g.theta[i]);
        for (int k = 0; k < s.count; ++k) {
            const std::size_t m = static_cast<std::size_t>(s.first + k);
            mx.push_back(g.x[i] + g.size[i] * rotate(shapes.member_centre[m], c, sn));
            mr.push_back(g.size[i] * shapes.member_radius[m]);
            owner.push_back(static_cast<int>(i));
            EXPECT_GE(mx.back().x - mr.back(), 0.0);
            EXPECT_LE(mx.back().x + mr.back(), 2.0);
            EXPECT_GE(mx.back().y - mr.back(), 0.0);
            EXPECT_LE(mx.back().y + mr.back(), 2.0);
        }
    }
    long long overlaps = 0;
    for (std::size_t p = 0; p < mx.size(); ++p)
        for (std::size_t q = p + 1; q < mx.size(); ++q)
            if (owner[p] != owner[q] && norm(mx[q] - mx[p]) < mr[p] + mr[q]) ++overlaps;
    EXPECT_EQ(overlaps, 0);
    // Orientations are uniform too: the mean of cos(3 theta) (the trimer's symmetry) ~ 0.
    double c3 = 0;
    for (double t : g.theta) c3 += std::cos(3 * t);
    const double count = static_cast<double>(g.count());
    EXPECT_LT(std::abs(c3 / count), 4.0 / std::sqrt(2.0 * count));
}

TEST(CreateGrains, AlphaZeroGivesDiscs) {
    auto d = sample(200, 0.0, 1, 1.0);
    const Simulation& sim = d->sim();
    for (std::size_t i = 0; i < sim.grains.count(); ++i) {
        const ShapeInfo& s = sim.shapes[static_cast<std::size_t>(sim.grains.shape[i])];
        EXPECT_EQ(s.kind, ShapeKind::disc);
        EXPECT_EQ(s.count, 1);
        const double r = sim.grains.size[i];
        EXPECT_NEAR(sim.grains.mass[i], 2600 * pi * r * r, 1e-12 * sim.grains.mass[i]);
        EXPECT_NEAR(sim.grains.inertia[i], 0.5 * sim.grains.mass[i] * r * r,
                    1e-12 * sim.grains.inertia[i]);
    }
}

TEST(CreateGrains, BadInputNamesTheWord) {
    Deck d;
    d.run("region box block 0 1 0 1");
    d.run("create_box box");
    auto message = [&](const std::string& line) {
        try {
            d.run(line);
        } catch (const std::exception& e) {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    EXPECT_NE(message("create_grains 10 shape clump alpha 0.3 radius 0.01 sed 1").find("sed"),
              std::string::npos);
    EXPECT_NE(message("create_grains 10 shape clump alpha 0.9 radius 0.01 seed 1").find("alpha"),
              std::string::npos);
    EXPECT_NE(message("create_grains 10 shape clump alpha 0.3 radius 0.01").find("seed"),
              std::string::npos);
    // more grains than the region's area holds: refused before any placement (issue 29)
    EXPECT_NE(message("create_grains 100000 shape disc radius 0.05 seed 1 attempts 100")
                  .find("too many grains for the region"),
              std::string::npos);
}

} // namespace
} // namespace granula
