// glibc's vector cos and sin (libmvec), called by name: every angle of a run goes through the
// same variant, the last ones of a count that is not a multiple of the width included (a
// compiler-vectorised loop would hand those to scalar cos and sin, which differ from libmvec's
// in the last bit, so a grain's orientation would depend on its place in the array). The wide
// variants take the tail in a masked (AVX-512) or padded (AVX2) vector.
#include "grains/Orientation.h"

#include <cmath>
#include <stdexcept>

#if defined(__x86_64__) && defined(__SSE2__) && defined(__GLIBC__)
#include <immintrin.h>
#define GRANULA_ORIENTATION_LIBMVEC 1
// glibc's x86_64 vector ABI: 'b' = SSE2, 2 lanes (libmvec picks its SSE4 code where it can),
// 'd' = AVX2, 4 lanes, 'e' = AVX-512, 8 lanes.
extern "C" __m128d _ZGVbN2v_cos(__m128d);
extern "C" __m128d _ZGVbN2v_sin(__m128d);
extern "C" [[gnu::target("avx2")]] __m256d _ZGVdN4v_cos(__m256d);
extern "C" [[gnu::target("avx2")]] __m256d _ZGVdN4v_sin(__m256d);
extern "C" [[gnu::target("avx512f")]] __m512d _ZGVeN8v_cos(__m512d);
extern "C" [[gnu::target("avx512f")]] __m512d _ZGVeN8v_sin(__m512d);
#endif

namespace granula {

namespace {

#if GRANULA_ORIENTATION_LIBMVEC
void cos_sin_sse2(const double* t, double* co, double* si, std::size_t n) {
    std::size_t i = 0;
    for (; i + 2 <= n; i += 2) {
        const __m128d x = _mm_loadu_pd(t + i);
        _mm_storeu_pd(co + i, _ZGVbN2v_cos(x));
        _mm_storeu_pd(si + i, _ZGVbN2v_sin(x));
    }
    if (i < n) { // the last angle of an odd count, through the same functions
        const __m128d x = _mm_set_pd(0.0, t[i]);
        co[i] = _mm_cvtsd_f64(_ZGVbN2v_cos(x));
        si[i] = _mm_cvtsd_f64(_ZGVbN2v_sin(x));
    }
}

[[gnu::target("avx2")]] void cos_sin_avx2(const double* t, double* co, double* si, std::size_t n) {
    std::size_t i = 0;
    for (; i + 4 <= n; i += 4) {
        const __m256d x = _mm256_loadu_pd(t + i);
        _mm256_storeu_pd(co + i, _ZGVdN4v_cos(x));
        _mm256_storeu_pd(si + i, _ZGVdN4v_sin(x));
    }
    if (i < n) {
        double x[4] = {0.0, 0.0, 0.0, 0.0}, c[4], s[4];
        for (std::size_t k = 0; i + k < n; ++k) x[k] = t[i + k];
        const __m256d v = _mm256_loadu_pd(x);
        _mm256_storeu_pd(c, _ZGVdN4v_cos(v));
        _mm256_storeu_pd(s, _ZGVdN4v_sin(v));
        for (std::size_t k = 0; i + k < n; ++k) {
            co[i + k] = c[k];
            si[i + k] = s[k];
        }
    }
}

[[gnu::target("avx512f")]] void cos_sin_avx512(const double* t, double* co, double* si,
                                               std::size_t n) {
    std::size_t i = 0;
    for (; i + 8 <= n; i += 8) {
        const __m512d x = _mm512_loadu_pd(t + i);
        _mm512_storeu_pd(co + i, _ZGVeN8v_cos(x));
        _mm512_storeu_pd(si + i, _ZGVeN8v_sin(x));
    }
    if (i < n) { // the masked-off lanes are zeros
        const __mmask8 m = static_cast<__mmask8>((1u << (n - i)) - 1u);
        const __m512d x = _mm512_maskz_loadu_pd(m, t + i);
        _mm512_mask_storeu_pd(co + i, m, _ZGVeN8v_cos(x));
        _mm512_mask_storeu_pd(si + i, m, _ZGVeN8v_sin(x));
    }
}

CosSinKernel widest_kernel() {
    if (__builtin_cpu_supports("avx512f")) return CosSinKernel::avx512;
    if (__builtin_cpu_supports("avx2")) return CosSinKernel::avx2;
    return CosSinKernel::sse2;
}
#else
void cos_sin_plain(const double* t, double* co, double* si, std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) {
        co[i] = std::cos(t[i]);
        si[i] = std::sin(t[i]);
    }
}
#endif

} // namespace

CosSinKernel cos_sin_kernel() {
#if GRANULA_ORIENTATION_LIBMVEC
    static const CosSinKernel kernel = widest_kernel(); // a CPU fact, the same for every run
    return kernel;
#else
    return CosSinKernel::sse2;
#endif
}

bool cos_sin_available(CosSinKernel kernel) {
    return static_cast<int>(kernel) <= static_cast<int>(cos_sin_kernel());
}

void cos_sin(const std::vector<double>& theta, std::vector<double>& c, std::vector<double>& s) {
    cos_sin(theta, c, s, cos_sin_kernel());
}

void cos_sin(const std::vector<double>& theta, std::vector<double>& c, std::vector<double>& s,
             CosSinKernel kernel) {
    if (!cos_sin_available(kernel))
        throw std::invalid_argument("cos_sin: this CPU does not run the requested kernel");
    const std::size_t n = theta.size();
    c.resize(n);
    s.resize(n);
#if GRANULA_ORIENTATION_LIBMVEC
    switch (kernel) {
    case CosSinKernel::avx512:
        cos_sin_avx512(theta.data(), c.data(), s.data(), n);
        return;
    case CosSinKernel::avx2:
        cos_sin_avx2(theta.data(), c.data(), s.data(), n);
        return;
    case CosSinKernel::sse2:
        cos_sin_sse2(theta.data(), c.data(), s.data(), n);
        return;
    }
#else
    (void)kernel;
    cos_sin_plain(theta.data(), c.data(), s.data(), n);
#endif
}

} // namespace granula
