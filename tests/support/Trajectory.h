#pragma once
// Two runs that must follow the same trajectory bit for bit (two kernels, two paths to the same
// forces): their grains' positions, angles and angular velocities compared as bit patterns, so
// that signed zeros and NaN payloads count too.
#include "grains/Grains.h"

#include <gtest/gtest.h>

#include <cstring>

namespace granula::test {

/// Success when every grain of a and b has the same x, theta and omega bit for bit; else the
/// first grain and column that differ.
inline ::testing::AssertionResult same_trajectory(const Grains& a, const Grains& b) {
    if (a.count() != b.count())
        return ::testing::AssertionFailure() << a.count() << " grains against " << b.count();
    for (std::size_t i = 0; i < a.count(); ++i) {
        const char* column = std::memcmp(&a.x[i], &b.x[i], sizeof(Vec2)) != 0             ? "x"
                             : std::memcmp(&a.theta[i], &b.theta[i], sizeof(double)) != 0 ? "theta"
                             : std::memcmp(&a.omega[i], &b.omega[i], sizeof(double)) != 0 ? "omega"
                                                                                          : nullptr;
        if (column != nullptr)
            return ::testing::AssertionFailure() << "grain " << i << " differs in " << column;
    }
    return ::testing::AssertionSuccess();
}

} // namespace granula::test
