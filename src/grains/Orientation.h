#pragma once
// cos and sin of every grain angle, in one vectorised pass. The world frame of each clump's
// members and polygon's vertices is refreshed every step, and one scalar sincos per grain costs
// as much as a clump's whole contact search; glibc's vector math library (libmvec, <= 4 ulp)
// does the same work several angles at a time: eight with AVX-512, four with AVX2, two with
// SSE2. The AVX-512 and AVX2 variants give the same bits (85 M angles compared, specials and
// huge arguments included; tests/unit/test_cos_sin.cpp checks a sample on every machine that
// has both), the SSE2 one differs from them in the last bit for ~15% of angles: a run's
// trajectory depends on whether the CPU has AVX2, as it does on the compiler and the libm.
#include <cstddef>
#include <vector>

namespace granula {

/// Which libmvec variant computes the angles.
enum class CosSinKernel {
    sse2,   ///< two angles at a time (or plain libm where libmvec is not available)
    avx2,   ///< four
    avx512, ///< eight
};

/// The widest kernel this CPU runs (what cos_sin uses).
CosSinKernel cos_sin_kernel();
/// Whether this CPU (and this build) runs `kernel`.
bool cos_sin_available(CosSinKernel kernel);

/// c[i] = cos(theta[i]), s[i] = sin(theta[i]); c and s are resized to theta's size.
void cos_sin(const std::vector<double>& theta, std::vector<double>& c, std::vector<double>& s);
/// The same with a chosen kernel, which must be available (for tests and benchmarks).
void cos_sin(const std::vector<double>& theta, std::vector<double>& c, std::vector<double>& s,
             CosSinKernel kernel);

} // namespace granula
