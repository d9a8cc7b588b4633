#pragma once
// Random numbers that are the same on every machine: std::mt19937_64's sequence is fixed by the
// standard, but the standard distributions are not, so the few we need are written here.
#include <cstdint>
#include <random>

namespace granula {

/// Uniform in [0, 1) with 53 random bits.
inline double uniform01(std::mt19937_64& rng) {
    return static_cast<double>(rng() >> 11) * 0x1.0p-53;
}

} // namespace granula
