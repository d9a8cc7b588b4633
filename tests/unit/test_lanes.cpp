// Lanes (two doubles in one vector) and pick (a conditional move): the polygon pair kernel
// computes both ends of a contact segment in two lanes and chooses with masks and moves instead
// of branches, and its forces must be the scalar path's bit for bit. Each lane operation is
// compared with the scalar operation by its bits, on random operands of many magnitudes, both
// signs, signed zeros and NaN.
#include "core/Lanes.h"
#include "core/Select.h"

#include "support/Bits.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <random>

using namespace granula;
using granula::test::bits;

namespace {

double draw(std::mt19937_64& rng) {
    std::uniform_real_distribution<double> mantissa(1.0, 2.0), exponent(-40.0, 40.0);
    std::uniform_int_distribution<int> pick_kind(0, 29);
    const int kind = pick_kind(rng);
    const double sign = kind % 2 == 0 ? 1.0 : -1.0;
    if (kind < 2) return sign * 0.0;
    if (kind == 2) return std::nan("");
    return sign * mantissa(rng) * std::ldexp(1.0, static_cast<int>(exponent(rng)));
}

/// Two random operands and the vector of them.
struct Operands {
    double lane0, lane1;
    Lanes both;
};
Operands draw_lanes(std::mt19937_64& rng) {
    const double lane0 = draw(rng), lane1 = draw(rng);
    return {lane0, lane1, lanes(lane0, lane1)};
}

/// Both lanes of r carry the bits of the scalar results r0 and r1.
::testing::AssertionResult same_bits(Lanes r, double r0, double r1) {
    if (bits(r[0]) == bits(r0) && bits(r[1]) == bits(r1)) return ::testing::AssertionSuccess();
    return ::testing::AssertionFailure()
           << "(" << r[0] << ", " << r[1] << ") vs (" << r0 << ", " << r1 << ")";
}

} // namespace

TEST(Lanes, ArithmeticIsTheScalarOperationLaneByLane) {
    std::mt19937_64 rng(20261220);
    for (int trial = 0; trial < 20000; ++trial) {
        const Operands a = draw_lanes(rng), b = draw_lanes(rng);
        const double s = draw(rng);
        ASSERT_TRUE(same_bits(a.both + b.both, a.lane0 + b.lane0, a.lane1 + b.lane1)) << trial;
        ASSERT_TRUE(same_bits(a.both - b.both, a.lane0 - b.lane0, a.lane1 - b.lane1)) << trial;
        ASSERT_TRUE(same_bits(a.both * b.both, a.lane0 * b.lane0, a.lane1 * b.lane1)) << trial;
        ASSERT_TRUE(same_bits(s * a.both, s * a.lane0, s * a.lane1)) << trial;
        ASSERT_TRUE(same_bits(a.both / s, a.lane0 / s, a.lane1 / s)) << trial;
        ASSERT_TRUE(same_bits(-a.both, -a.lane0, -a.lane1)) << trial;
        ASSERT_TRUE(same_bits(abs(a.both), std::abs(a.lane0), std::abs(a.lane1))) << trial;
        const LaneMask less = (a.both < b.both);
        const LaneMask greater = (a.both > b.both);
        ASSERT_EQ(less[0] != 0, a.lane0 < b.lane0) << trial;
        ASSERT_EQ(less[1] != 0, a.lane1 < b.lane1) << trial;
        ASSERT_EQ(greater[0] != 0, a.lane0 > b.lane0) << trial;
        ASSERT_EQ(greater[1] != 0, a.lane1 > b.lane1) << trial;
    }
}

TEST(Lanes, MasksChooseOneOperandAndLeaveSumsUnchanged) {
    std::mt19937_64 rng(7);
    for (int trial = 0; trial < 20000; ++trial) {
        const Operands oa = draw_lanes(rng), ob = draw_lanes(rng);
        const double a0 = oa.lane0, a1 = oa.lane1, b0 = ob.lane0, b1 = ob.lane1;
        const Lanes a = oa.both, b = ob.both;
        const double x = draw(rng);
        for (const bool c0 : {true, false})
            for (const bool c1 : {true, false}) {
                const LaneMask m = lanes(c0 ? 1.0 : 0.0, c1 ? 1.0 : 0.0) != 0.0;
                const Lanes chosen = select(m, a, b), flipped = negate_where(m, a);
                ASSERT_EQ(bits(chosen[0]), bits(c0 ? a0 : b0)) << trial;
                ASSERT_EQ(bits(chosen[1]), bits(c1 ? a1 : b1)) << trial;
                ASSERT_EQ(bits(flipped[0]), bits(c0 ? -a0 : a0)) << trial;
                ASSERT_EQ(bits(flipped[1]), bits(c1 ? -a1 : a1)) << trial;
                // A lane left out of a running sum must change no bit of it, signed zeros of
                // the sum included; a lane kept adds or subtracts exactly itself.
                const Lanes sub = keep_or_plus_zero(m, a), add = keep_or_minus_zero(m, a);
                for (const double y : {x, 0.0, -0.0})
                    for (int k = 0; k < 2; ++k) {
                        const bool kept = k == 0 ? c0 : c1;
                        const double ak = k == 0 ? a0 : a1;
                        ASSERT_EQ(bits(y - sub[k]), bits(kept ? y - ak : y)) << trial;
                        ASSERT_EQ(bits(y + add[k]), bits(kept ? y + ak : y)) << trial;
                    }
            }
    }
}

TEST(Select, PickIsTheConditionalForIntegersAndPointers) {
    const double block[4] = {1.0, 2.0, 3.0, 4.0};
    for (const bool c : {true, false}) {
        EXPECT_EQ(pick(c, 7, -3), c ? 7 : -3);
        EXPECT_EQ(pick(c, std::uint32_t{0xffff0001u}, std::uint32_t{2}), c ? 0xffff0001u : 2u);
        EXPECT_EQ(pick(c, std::int64_t{-5}, std::int64_t{1} << 40), c ? -5 : std::int64_t{1} << 40);
        EXPECT_EQ(pick(c, block + 1, block + 3), c ? block + 1 : block + 3);
    }
    // The condition as a computed value (not a constant the compiler folds).
    std::mt19937 rng(3);
    for (int trial = 0; trial < 1000; ++trial) {
        const int a = static_cast<int>(rng()), b = static_cast<int>(rng());
        const bool c = (rng() & 1u) != 0;
        ASSERT_EQ(pick(c, a, b), c ? a : b);
    }
}

// Lanes4 (two pairs' ends side by side, the two-pair law of pair_style polygon/shadow): join,
// spread and half move lanes without changing their bits, and the arithmetic, select and abs
// are the scalar operations lane by lane, as for Lanes.
TEST(Lanes, FourLanesAreTwoPairsOfLanesSideBySide) {
    std::mt19937_64 rng(20261221);
    for (int trial = 0; trial < 20000; ++trial) {
        const Operands a = draw_lanes(rng), b = draw_lanes(rng), c = draw_lanes(rng),
                       d = draw_lanes(rng);
        const Lanes4 x = join(a.both, b.both), y = join(c.both, d.both);
        ASSERT_TRUE(same_bits(half<0>(x), a.lane0, a.lane1)) << trial;
        ASSERT_TRUE(same_bits(half<1>(x), b.lane0, b.lane1)) << trial;
        const double s = draw(rng), t = draw(rng);
        const Lanes4 st = spread(s, t);
        ASSERT_TRUE(same_bits(half<0>(st), s, s)) << trial;
        ASSERT_TRUE(same_bits(half<1>(st), t, t)) << trial;
        // Each operation on four lanes, split: the two-lane operation on each pair's lanes.
        ASSERT_TRUE(
            same_bits(half<0>(x * y + st), (a.both * c.both + s)[0], (a.both * c.both + s)[1]))
            << trial;
        ASSERT_TRUE(
            same_bits(half<1>(x * y + st), (b.both * d.both + t)[0], (b.both * d.both + t)[1]))
            << trial;
        ASSERT_TRUE(
            same_bits(half<1>(x / y - x), b.lane0 / d.lane0 - b.lane0, b.lane1 / d.lane1 - b.lane1))
            << trial;
        ASSERT_TRUE(same_bits(half<0>(abs(x)), std::abs(a.lane0), std::abs(a.lane1))) << trial;
        ASSERT_TRUE(same_bits(half<1>(abs(x)), std::abs(b.lane0), std::abs(b.lane1))) << trial;
        const LaneMask4 less = x < y;
        const LaneMask lo = half<0>(less), hi = half<1>(less);
        ASSERT_EQ(lo[0] != 0, a.lane0 < c.lane0) << trial;
        ASSERT_EQ(lo[1] != 0, a.lane1 < c.lane1) << trial;
        ASSERT_EQ(hi[0] != 0, b.lane0 < d.lane0) << trial;
        ASSERT_EQ(hi[1] != 0, b.lane1 < d.lane1) << trial;
        const Lanes4 chosen = select(less, x, y);
        ASSERT_TRUE(
            same_bits(half<0>(chosen), lo[0] ? a.lane0 : c.lane0, lo[1] ? a.lane1 : c.lane1))
            << trial;
        ASSERT_TRUE(
            same_bits(half<1>(chosen), hi[0] ? b.lane0 : d.lane0, hi[1] ? b.lane1 : d.lane1))
            << trial;
        const LaneMask4 masks = join(a.both > 0.0, b.both > 0.0);
        ASSERT_EQ(half<1>(masks)[1] != 0, b.lane1 > 0.0) << trial;
    }
}
