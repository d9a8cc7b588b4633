// cos_sin (src/grains/Orientation.cpp): the world frame of every grain comes from it each step. It
// calls libmvec's vector cos and sin (within 4 ulp, their documented bound), so every kernel this
// CPU runs is checked against long double references over the angles a run meets; a grain's cos
// and sin must not depend on where the grain sits in the array (a vector loop's remainder takes
// another path), and the AVX2 and AVX-512 kernels must agree bit for bit (the same run on either
// kind of CPU).
#include "grains/Orientation.h"

#include "support/Bits.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

using namespace granula;
using granula::test::bits;

namespace {

const CosSinKernel all_kernels[] = {CosSinKernel::sse2, CosSinKernel::avx2, CosSinKernel::avx512};

std::vector<double> angles_of_runs() {
    std::mt19937_64 rng(20261220);
    std::vector<double> theta;
    // Orientations of a run (a few turns either way), long runs' (hundreds of turns), small
    // angles, and the exact multiples of pi/2 where one of the two crosses zero.
    std::uniform_real_distribution<double> turns(-30.0, 30.0), many(-3000.0, 3000.0),
        exponent(-12.0, 0.0);
    for (int k = 0; k < 20000; ++k) theta.push_back(turns(rng));
    for (int k = 0; k < 5000; ++k) theta.push_back(many(rng));
    for (int k = 0; k < 5000; ++k)
        theta.push_back((k % 2 ? -1.0 : 1.0) * std::pow(10.0, exponent(rng)));
    for (int k = -8; k <= 8; ++k) theta.push_back(k * 1.5707963267948966);
    theta.push_back(0.0);
    theta.push_back(-0.0);
    return theta;
}

/// The error of `value` against the exact `reference`, in units of the last place of the double
/// nearest the reference.
double ulps(double value, long double reference) {
    const double r = static_cast<double>(reference);
    const double ulp = std::nextafter(std::abs(r), INFINITY) - std::abs(r);
    return static_cast<double>(std::abs(static_cast<long double>(value) - reference)) / ulp;
}

} // namespace

TEST(CosSin, CosAndSinWithinFourUlpsOfTheExactValues) {
    const std::vector<double> theta = angles_of_runs();
    for (CosSinKernel kernel : all_kernels) {
        if (!cos_sin_available(kernel)) continue;
        SCOPED_TRACE(static_cast<int>(kernel));
        std::vector<double> c, s;
        cos_sin(theta, c, s, kernel);
        ASSERT_EQ(c.size(), theta.size());
        ASSERT_EQ(s.size(), theta.size());
        double worst_c = 0.0, worst_s = 0.0;
        for (std::size_t i = 0; i < theta.size(); ++i) {
            const long double t = theta[i];
            worst_c = std::max(worst_c, ulps(c[i], std::cos(t)));
            worst_s = std::max(worst_s, ulps(s[i], std::sin(t)));
            // A rotation: the frame stays orthonormal to rounding.
            ASSERT_NEAR(c[i] * c[i] + s[i] * s[i], 1.0, 1e-15) << "theta = " << theta[i];
        }
        EXPECT_LE(worst_c, 4.0);
        EXPECT_LE(worst_s, 4.0);
        EXPECT_EQ(bits(c[theta.size() - 2]), bits(1.0));
        EXPECT_EQ(bits(s[theta.size() - 2]), bits(0.0));
    }
}

TEST(CosSin, RunsWithTheWidestKernelOfTheCpu) {
    std::vector<double> c_default, s_default, c, s;
    const std::vector<double> theta = angles_of_runs();
    cos_sin(theta, c_default, s_default);
    cos_sin(theta, c, s, cos_sin_kernel());
    for (std::size_t i = 0; i < theta.size(); ++i) {
        ASSERT_EQ(bits(c[i]), bits(c_default[i])) << i;
        ASSERT_EQ(bits(s[i]), bits(s_default[i])) << i;
    }
    EXPECT_TRUE(cos_sin_available(CosSinKernel::sse2));
#if defined(__x86_64__) && defined(__GLIBC__)
    if (__builtin_cpu_supports("avx512f")) {
        EXPECT_EQ(cos_sin_kernel(), CosSinKernel::avx512);
    } else if (__builtin_cpu_supports("avx2")) {
        EXPECT_EQ(cos_sin_kernel(), CosSinKernel::avx2);
    }
#endif
}

TEST(CosSin, Avx2AndAvx512KernelsAgreeBitForBit) {
    if (!cos_sin_available(CosSinKernel::avx512)) GTEST_SKIP() << "this CPU has no AVX-512";
    std::vector<double> theta = angles_of_runs();
    // Huge arguments (the slow reduction path), subnormals and the specials too.
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> huge(-1e300, 1e300), big(-1e10, 1e10);
    for (int k = 0; k < 4000; ++k) theta.push_back(huge(rng));
    for (int k = 0; k < 4000; ++k) theta.push_back(big(rng));
    theta.insert(theta.end(), {1e-310, -4.9e-324, INFINITY, -INFINITY, NAN});
    std::vector<double> c4, s4, c8, s8;
    cos_sin(theta, c4, s4, CosSinKernel::avx2);
    cos_sin(theta, c8, s8, CosSinKernel::avx512);
    for (std::size_t i = 0; i < theta.size(); ++i) {
        ASSERT_EQ(bits(c4[i]), bits(c8[i])) << "theta = " << theta[i];
        ASSERT_EQ(bits(s4[i]), bits(s8[i])) << "theta = " << theta[i];
    }
}

TEST(CosSin, AnAnglesCosAndSinDoNotDependOnItsPlaceInTheArray) {
    const std::vector<double> angles{0.3,  -2.7182818, 12.5663706, 1e-7, 3.1415926535897931,
                                     -0.5, 7.25,       100.125,    -33.3};
    for (CosSinKernel kernel : all_kernels) {
        if (!cos_sin_available(kernel)) continue;
        SCOPED_TRACE(static_cast<int>(kernel));
        std::vector<double> c_ref, s_ref;
        cos_sin(angles, c_ref, s_ref, kernel);
        // Every array length from 0 to 19 with every angle at every place, so each angle comes
        // out of the body of the loop and of its tail, for widths 2, 4 and 8.
        for (std::size_t n = 0; n <= 19; ++n)
            for (std::size_t shift = 0; shift < angles.size(); ++shift) {
                std::vector<double> theta(n), c, s;
                for (std::size_t i = 0; i < n; ++i) theta[i] = angles[(i + shift) % angles.size()];
                cos_sin(theta, c, s, kernel);
                ASSERT_EQ(c.size(), n);
                for (std::size_t i = 0; i < n; ++i) {
                    const std::size_t a = (i + shift) % angles.size();
                    ASSERT_EQ(bits(c[i]), bits(c_ref[a])) << "n " << n << " place " << i;
                    ASSERT_EQ(bits(s[i]), bits(s_ref[a])) << "n " << n << " place " << i;
                }
            }
    }
}
