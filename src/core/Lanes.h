#pragma once
// Two doubles in one vector (GCC's vector extensions: one SSE2 register on x86-64, a pair of
// scalars elsewhere), for the hot kernels that do the same arithmetic on both ends of a contact
// segment: each lane gets the IEEE operation its scalar code would, so the results are the same
// bit for bit, and a choice between lanes is a mask rather than a branch (tests/unit/
// test_lanes.cpp).
#include <cstdint>

namespace granula {

using Lanes = double __attribute__((vector_size(16)));
/// A comparison's answer per lane: all ones (true) or all zeros.
using LaneMask = std::int64_t __attribute__((vector_size(16)));

inline Lanes lanes(double lane0, double lane1) {
    return Lanes{lane0, lane1};
}
inline Lanes broadcast(double a) {
    return Lanes{a, a};
}
/// m ? a : b, lane by lane: exactly one operand's bits.
inline Lanes select(LaneMask m, Lanes a, Lanes b) {
    return reinterpret_cast<Lanes>((reinterpret_cast<LaneMask>(a) & m) |
                                   (reinterpret_cast<LaneMask>(b) & ~m));
}
/// m ? -a : a, lane by lane (the sign bit flipped, as unary minus does).
inline Lanes negate_where(LaneMask m, Lanes a) {
    return reinterpret_cast<Lanes>(reinterpret_cast<LaneMask>(a) ^
                                   (m & LaneMask{INT64_MIN, INT64_MIN}));
}
/// |a|, lane by lane (the sign bit cleared, as std::abs does).
inline Lanes abs(Lanes a) {
    return reinterpret_cast<Lanes>(reinterpret_cast<LaneMask>(a) & LaneMask{INT64_MAX, INT64_MAX});
}
/// a where m, else +0 (a term that is then subtracted: x - (+0) is x, signed zeros included).
inline Lanes keep_or_plus_zero(LaneMask m, Lanes a) {
    return reinterpret_cast<Lanes>(reinterpret_cast<LaneMask>(a) & m);
}
/// a where m, else -0 (a term that is then added: x + (-0) is x, signed zeros included).
inline Lanes keep_or_minus_zero(LaneMask m, Lanes a) {
    return reinterpret_cast<Lanes>((reinterpret_cast<LaneMask>(a) & m) |
                                   (~m & LaneMask{INT64_MIN, INT64_MIN}));
}

/// Four doubles in one vector (one AVX register in code compiled for AVX, two SSE2 registers
/// otherwise): the ends of two contact segments, lanes 0-1 the first pair's and 2-3 the second's,
/// for a kernel that runs the law of two pairs at once. The same operations lane by lane as
/// Lanes, so the same bits.
using Lanes4 = double __attribute__((vector_size(32)));
using LaneMask4 = std::int64_t __attribute__((vector_size(32)));

/// {a, b}: two pairs' two-lane values side by side.
inline Lanes4 join(Lanes a, Lanes b) {
    return __builtin_shufflevector(a, b, 0, 1, 2, 3);
}
inline LaneMask4 join(LaneMask a, LaneMask b) {
    return __builtin_shufflevector(a, b, 0, 1, 2, 3);
}
/// {a, a, b, b}: a value per pair, spread over its two lanes.
inline Lanes4 spread(double a, double b) {
    return Lanes4{a, a, b, b};
}
/// The lanes of pair k (0: lanes 0-1, 1: lanes 2-3).
template <int K> inline Lanes half(Lanes4 a) {
    return __builtin_shufflevector(a, a, 2 * K, 2 * K + 1);
}
template <int K> inline LaneMask half(LaneMask4 a) {
    return __builtin_shufflevector(a, a, 2 * K, 2 * K + 1);
}
inline Lanes4 select(LaneMask4 m, Lanes4 a, Lanes4 b) {
    return reinterpret_cast<Lanes4>((reinterpret_cast<LaneMask4>(a) & m) |
                                    (reinterpret_cast<LaneMask4>(b) & ~m));
}
inline Lanes4 abs(Lanes4 a) {
    return reinterpret_cast<Lanes4>(reinterpret_cast<LaneMask4>(a) &
                                    LaneMask4{INT64_MAX, INT64_MAX, INT64_MAX, INT64_MAX});
}

} // namespace granula
