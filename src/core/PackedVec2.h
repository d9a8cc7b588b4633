#pragma once
// A 2D vector in one SSE2 register, for the hot kernels that run short of registers with Vec2's
// two scalars (a polygon pair's kernel has a dozen vectors live: as Vec2 half of them go to the
// stack). Every operation is the IEEE operation Vec2's does, lane by lane, and dot and cross sum
// the same two products in the same order, so results are those of Vec2 bit for bit
// (tests/unit/test_packed_vec2.cpp). Without SSE2 it is Vec2 itself.
#include "core/Vec2.h"

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace granula {

#if defined(__SSE2__)

struct PackedVec2 {
    __m128d v; ///< x in the low lane, y in the high one
};

inline PackedVec2 pack(double x, double y) {
    return {_mm_set_pd(y, x)};
}
inline PackedVec2 load(const Vec2& a) {
    return {_mm_loadu_pd(&a.x)};
}
inline void store(Vec2& out, PackedVec2 a) {
    _mm_storeu_pd(&out.x, a.v);
}
inline double x_of(PackedVec2 a) {
    return _mm_cvtsd_f64(a.v);
}
inline double y_of(PackedVec2 a) {
    return _mm_cvtsd_f64(_mm_unpackhi_pd(a.v, a.v));
}
inline Vec2 unpack(PackedVec2 a) {
    return {x_of(a), y_of(a)};
}
inline PackedVec2 operator+(PackedVec2 a, PackedVec2 b) {
    return {_mm_add_pd(a.v, b.v)};
}
inline PackedVec2 operator-(PackedVec2 a, PackedVec2 b) {
    return {_mm_sub_pd(a.v, b.v)};
}
inline PackedVec2 operator-(PackedVec2 a) {
    return {_mm_xor_pd(a.v, _mm_set1_pd(-0.0))};
}
inline PackedVec2 operator*(double s, PackedVec2 a) {
    return {_mm_mul_pd(_mm_set1_pd(s), a.v)};
}
/// a.x b.x + a.y b.y, as Vec2's dot.
inline double dot(PackedVec2 a, PackedVec2 b) {
    const __m128d m = _mm_mul_pd(a.v, b.v);
    return _mm_cvtsd_f64(m) + _mm_cvtsd_f64(_mm_unpackhi_pd(m, m));
}
/// a.x b.y - a.y b.x, as Vec2's cross.
inline double cross(PackedVec2 a, PackedVec2 b) {
    const __m128d m = _mm_mul_pd(a.v, _mm_shuffle_pd(b.v, b.v, 1));
    return _mm_cvtsd_f64(m) - _mm_cvtsd_f64(_mm_unpackhi_pd(m, m));
}
/// (-a.y, a.x).
inline PackedVec2 perp(PackedVec2 a) {
    return {_mm_xor_pd(_mm_shuffle_pd(a.v, a.v, 1), _mm_set_pd(0.0, -0.0))};
}
/// omega x r = (-w r.y, w r.x) = w perp(r): negating before or after the product is exact.
inline PackedVec2 cross(double w, PackedVec2 r) {
    return w * perp(r);
}
/// Vec2's rotate: (c a.x - s a.y, s a.x + c a.y); x - y is x + (-y) exactly, and a sum of two
/// terms is the same in either order.
inline PackedVec2 rotate(PackedVec2 a, double c, double s) {
    const __m128d ca = _mm_mul_pd(_mm_set1_pd(c), a.v);
    const __m128d sa = _mm_mul_pd(_mm_set1_pd(s), _mm_shuffle_pd(a.v, a.v, 1));
    return {_mm_add_pd(ca, _mm_xor_pd(sa, _mm_set_pd(0.0, -0.0)))};
}

#else

using PackedVec2 = Vec2;
inline PackedVec2 pack(double x, double y) {
    return {x, y};
}
inline PackedVec2 load(const Vec2& a) {
    return a;
}
inline void store(Vec2& out, PackedVec2 a) {
    out = a;
}
inline double x_of(PackedVec2 a) {
    return a.x;
}
inline double y_of(PackedVec2 a) {
    return a.y;
}
inline Vec2 unpack(PackedVec2 a) {
    return a;
}

#endif

} // namespace granula
