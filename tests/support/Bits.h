#pragma once
// A double's bit pattern, for the tests that require results bit for bit (signed zeros and NaN
// payloads included, which == does not tell apart).
#include <cstdint>
#include <cstring>

namespace granula::test {

inline std::uint64_t bits(double v) {
    std::uint64_t b;
    std::memcpy(&b, &v, sizeof b);
    return b;
}

} // namespace granula::test
