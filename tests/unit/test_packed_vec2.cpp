// PackedVec2 (a 2D vector in one SSE2 register) must give Vec2's results bit for bit: the polygon
// pair kernel computes with it and its forces must be those of the general path, which computes
// with Vec2. Random operands over many magnitudes and both signs, signed zeros included; every
// operation is compared by its bits.
#include "core/PackedVec2.h"

#include "support/Bits.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <random>

using namespace granula;
using granula::test::bits;

namespace {

::testing::AssertionResult same(double packed, double plain) {
    if (bits(packed) == bits(plain)) return ::testing::AssertionSuccess();
    return ::testing::AssertionFailure() << packed << " vs " << plain;
}

::testing::AssertionResult same(PackedVec2 packed, Vec2 plain) {
    const Vec2 p = unpack(packed);
    if (bits(p.x) == bits(plain.x) && bits(p.y) == bits(plain.y))
        return ::testing::AssertionSuccess();
    return ::testing::AssertionFailure()
           << "(" << p.x << ", " << p.y << ") vs (" << plain.x << ", " << plain.y << ")";
}

/// A double of random sign and magnitude (1e-12 to 1e12), now and then a signed zero.
double draw(std::mt19937_64& rng) {
    std::uniform_real_distribution<double> mantissa(1.0, 2.0), exponent(-40.0, 40.0);
    std::uniform_int_distribution<int> pick(0, 19);
    const double sign = pick(rng) % 2 == 0 ? 1.0 : -1.0;
    if (pick(rng) == 0) return sign * 0.0;
    return sign * mantissa(rng) * std::ldexp(1.0, static_cast<int>(exponent(rng)));
}

} // namespace

TEST(PackedVec2, EveryOperationIsVec2sBitForBit) {
    std::mt19937_64 rng(20261215);
    int inexact = 0; // operations whose result was rounded: the comparison then means something
    for (int trial = 0; trial < 20000; ++trial) {
        const Vec2 a{draw(rng), draw(rng)}, b{draw(rng), draw(rng)};
        const double s = draw(rng), c = draw(rng);
        const PackedVec2 pa = pack(a.x, a.y), pb = load(b);
        ASSERT_TRUE(same(pa, a));
        ASSERT_TRUE(same(x_of(pb), b.x));
        ASSERT_TRUE(same(y_of(pb), b.y));
        ASSERT_TRUE(same(pa + pb, a + b)) << trial;
        ASSERT_TRUE(same(pa - pb, a - b)) << trial;
        ASSERT_TRUE(same(-pa, -a)) << trial;
        ASSERT_TRUE(same(s * pa, s * a)) << trial;
        ASSERT_TRUE(same(dot(pa, pb), dot(a, b))) << trial;
        ASSERT_TRUE(same(cross(pa, pb), cross(a, b))) << trial;
        ASSERT_TRUE(same(perp(pa), perp(a))) << trial;
        ASSERT_TRUE(same(cross(s, pa), cross(s, a))) << trial;
        ASSERT_TRUE(same(rotate(pa, c, s), rotate(a, c, s))) << trial;
        ASSERT_TRUE(same(rotate(pa, c, -s), rotate(a, c, -s))) << trial;
        Vec2 stored;
        store(stored, pa - pb);
        ASSERT_TRUE(same(load(stored), a - b));
        inexact += dot(a, b) != static_cast<double>(static_cast<long double>(a.x) * b.x +
                                                    static_cast<long double>(a.y) * b.y)
                       ? 1
                       : 0;
    }
    EXPECT_GT(inexact, 1000); // the operands do exercise rounding
}

TEST(PackedVec2, AnExpressionOfTheKernelIsVec2sBitForBit) {
    // The pair kernel's relative velocity, force and torque at a point, written both ways.
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (int trial = 0; trial < 5000; ++trial) {
        const Vec2 x{u(rng), u(rng)}, ci{u(rng), u(rng)}, cj{u(rng), u(rng)};
        const Vec2 vi{u(rng), u(rng)}, vj{u(rng), u(rng)}, n{u(rng), u(rng)};
        const double wi = u(rng), wj = u(rng), fn = u(rng), ft = u(rng);
        const Vec2 vrel = (vj + cross(wj, x - cj)) - (vi + cross(wi, x - ci));
        const Vec2 F = fn * n + ft * perp(n);
        const PackedVec2 px = load(x), pci = load(ci), pcj = load(cj), pn = load(n);
        const PackedVec2 pvrel =
            (load(vj) + cross(wj, px - pcj)) - (load(vi) + cross(wi, px - pci));
        const PackedVec2 pF = fn * pn + ft * perp(pn);
        ASSERT_TRUE(same(pvrel, vrel)) << trial;
        ASSERT_TRUE(same(pF, F)) << trial;
        ASSERT_TRUE(same(-dot(pvrel, pn), -dot(vrel, n))) << trial;
        ASSERT_TRUE(same(dot(pvrel, perp(pn)), dot(vrel, perp(n)))) << trial;
        ASSERT_TRUE(same(cross(px - pci, pF), cross(x - ci, F))) << trial;
    }
}
