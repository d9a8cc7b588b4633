// Compiled with -ffast-math (CMakeLists.txt): that is what makes glibc declare its vector sin
// and cos, so that the portable loops call libmvec. The loops are element-wise, so fast-math's
// reassociation licence changes nothing else; the results are the same on every run.
#include "grains/Orientation.h"

#include <cmath>

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#define GRANULA_ORIENTATION_AVX2 1
#endif

namespace granula {

namespace {

#if GRANULA_ORIENTATION_AVX2
// libmvec's AVX2 variants (glibc's x86_64 vector ABI, 'd' = AVX2, 4 lanes), called by name: the
// compiler picks them only in code built for AVX2, and the rest of Granula is built for the
// baseline. They take half the time of the SSE variants that the portable loops call, and agree
// bit for bit with the AVX-512 ones; they differ from the SSE ones in the last bits (both within
// libmvec's 4 ulp), so a machine without AVX2 computes slightly different orientations.
extern "C" __attribute__((target("avx2"))) __m256d _ZGVdN4v_cos(__m256d);
extern "C" __attribute__((target("avx2"))) __m256d _ZGVdN4v_sin(__m256d);

__attribute__((target("avx2"))) void cos_sin_avx2(const double* t, double* co, double* si,
                                                  std::size_t n) {
    std::size_t i = 0;
    for (; i + 4 <= n; i += 4) {
        const __m256d x = _mm256_loadu_pd(t + i);
        _mm256_storeu_pd(co + i, _ZGVdN4v_cos(x));
        _mm256_storeu_pd(si + i, _ZGVdN4v_sin(x));
    }
    if (i == n) return;
    // The last angles through the same functions (a padded copy), so that an angle's cos and sin
    // do not depend on where it sits in the array.
    double in[4] = {0.0, 0.0, 0.0, 0.0}, c[4], s[4];
    for (std::size_t k = i; k < n; ++k) in[k - i] = t[k];
    const __m256d x = _mm256_loadu_pd(in);
    _mm256_storeu_pd(c, _ZGVdN4v_cos(x));
    _mm256_storeu_pd(s, _ZGVdN4v_sin(x));
    for (std::size_t k = i; k < n; ++k) {
        co[k] = c[k - i];
        si[k] = s[k - i];
    }
}
#endif

} // namespace

void cos_sin(const std::vector<double>& theta, std::vector<double>& c, std::vector<double>& s) {
    const std::size_t n = theta.size();
    c.resize(n);
    s.resize(n);
    const double* __restrict t = theta.data();
    double* __restrict co = c.data();
    double* __restrict si = s.data();
#if GRANULA_ORIENTATION_AVX2
    if (__builtin_cpu_supports("avx2")) {
        cos_sin_avx2(t, co, si, n);
        return;
    }
#endif
    // Two loops, not one: gcc fuses cos and sin of one angle into scalar sincos, which has no
    // vector variant.
    for (std::size_t i = 0; i < n; ++i) co[i] = std::cos(t[i]);
    for (std::size_t i = 0; i < n; ++i) si[i] = std::sin(t[i]);
}

} // namespace granula
