#include "grains/Grains.h"

namespace granula {

namespace {
template <class T>
void permute_column(std::vector<T>& column, const std::vector<std::size_t>& order) {
    std::vector<T> out(column.size());
    for (std::size_t r = 0; r < order.size(); ++r) out[r] = column[order[r]];
    column.swap(out);
}
} // namespace

void Grains::permute(const std::vector<std::size_t>& order) {
    permute_column(x, order);
    permute_column(v, order);
    permute_column(theta, order);
    permute_column(omega, order);
    permute_column(f, order);
    permute_column(torque, order);
    permute_column(mass, order);
    permute_column(inertia, order);
    permute_column(shape, order);
    permute_column(size, order);
    permute_column(density, order);
    permute_column(tag, order);
    permute_column(mask, order);
    permute_column(mu, order);
}

} // namespace granula
