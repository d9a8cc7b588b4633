#pragma once
// Branch-free choices for the hot kernels: c ? a : b as a conditional move, for the choices that
// are random from one pair to the next (which polygon holds the reference edge, whether a contact
// end is a corner inside the reference edge). A branch there is mispredicted on about every other
// pair once a scene is too large for the predictor to learn it (doc/validation/benchmark.md,
// eleventh pass), and GCC turns a plain ?: into a branch when the two sides compute more than a
// value each. On x86-64 the move is written out (test and cmov); elsewhere it is the plain ?:.
#include <cstdint>
#include <type_traits>

namespace granula {

/// c ? a : b for integers, enums and pointers of 4 or 8 bytes, without a branch.
template <class T> [[gnu::always_inline]] inline T pick(bool c, T a, T b) {
    static_assert(std::is_integral_v<T> || std::is_enum_v<T> || std::is_pointer_v<T>);
    static_assert(sizeof(T) == 4 || sizeof(T) == 8);
#if defined(__x86_64__)
    const unsigned flag = c;
    if constexpr (sizeof(T) == 8)
        asm("test %k1, %k1\n\tcmovnz %q2, %q0" : "+r"(b) : "r"(flag), "r"(a) : "cc");
    else
        asm("test %k1, %k1\n\tcmovnz %k2, %k0" : "+r"(b) : "r"(flag), "r"(a) : "cc");
    return b;
#else
    return c ? a : b;
#endif
}

} // namespace granula
