// glibc's vector cos and sin (libmvec), called by name: every angle goes through the same
// two-lane functions, the last one of an odd count included (a compiler-vectorised loop would
// hand that one to scalar cos and sin, which differ from libmvec's in the last bit, so a grain's
// orientation would depend on its place in the array).
#include "grains/Orientation.h"

#include <cmath>

#if defined(__x86_64__) && defined(__SSE2__) && defined(__GLIBC__)
#include <emmintrin.h>
#define GRANULA_ORIENTATION_LIBMVEC 1
// glibc's x86_64 vector ABI: 'b' = SSE2, 2 lanes (libmvec picks its SSE4 code where it can).
extern "C" __m128d _ZGVbN2v_cos(__m128d);
extern "C" __m128d _ZGVbN2v_sin(__m128d);
#endif

namespace granula {

void cos_sin(const std::vector<double>& theta, std::vector<double>& c, std::vector<double>& s) {
    const std::size_t n = theta.size();
    c.resize(n);
    s.resize(n);
    const double* t = theta.data();
    double* co = c.data();
    double* si = s.data();
#if GRANULA_ORIENTATION_LIBMVEC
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
#else
    for (std::size_t i = 0; i < n; ++i) {
        co[i] = std::cos(t[i]);
        si[i] = std::sin(t[i]);
    }
#endif
}

} // namespace granula
