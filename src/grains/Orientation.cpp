// Compiled with -ffast-math (CMakeLists.txt): that is what makes glibc declare its vector sin
// and cos, so that these loops call libmvec. The loops are element-wise, so fast-math's
// reassociation licence changes nothing else; the results are the same on every run.
#include "grains/Orientation.h"

#include <cmath>

namespace granula {

void cos_sin(const std::vector<double>& theta, std::vector<double>& c, std::vector<double>& s) {
    const std::size_t n = theta.size();
    c.resize(n);
    s.resize(n);
    const double* __restrict t = theta.data();
    double* __restrict co = c.data();
    double* __restrict si = s.data();
    // Two loops, not one: gcc fuses cos and sin of one angle into scalar sincos, which has no
    // vector variant.
    for (std::size_t i = 0; i < n; ++i) co[i] = std::cos(t[i]);
    for (std::size_t i = 0; i < n; ++i) si[i] = std::sin(t[i]);
}

} // namespace granula
