#pragma once
// cos and sin of every grain angle, in one vectorised pass. The world frame of each clump's
// members and polygon's vertices is refreshed every step, and one scalar sincos per grain costs
// as much as a clump's whole contact search; glibc's vector math library (libmvec, <= 4 ulp)
// does the same work two angles at a time. (Its AVX2 variants, four at a time and twice as fast
// alone, made the polygon bench's step slower: doc/validation/benchmark.md, tenth pass.)
#include <cstddef>
#include <vector>

namespace granula {

/// c[i] = cos(theta[i]), s[i] = sin(theta[i]); c and s are resized to theta's size.
void cos_sin(const std::vector<double>& theta, std::vector<double>& c, std::vector<double>& s);

} // namespace granula
