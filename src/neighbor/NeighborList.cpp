#include "neighbor/NeighborList.h"

#include "grains/Grains.h"
#include "grains/Shapes.h"
#include "grains/Walls.h"

#include <algorithm>
#include <cmath>

namespace granula {

void NeighborList::build(const Grains& grains, const Shapes& shapes, const Box& box) {
    const int n = static_cast<int>(grains.count());
    bounding_radius.resize(n);
    double rmax = 0.0, rmin = 1e300;
    for (int i = 0; i < n; ++i) {
        bounding_radius[i] = grains.size[i] * shapes[grains.shape[i]].bounding_radius;
        rmax = std::max(rmax, bounding_radius[i]);
        rmin = std::min(rmin, bounding_radius[i]);
    }
    if (n == 0) rmin = rmax = 0.0;
    skin_used = settings.skin >= 0.0 ? settings.skin : 0.3 * rmin;

    old_first_.swap(first);
    old_partner_.swap(partner);
    first.assign(n + 1, 0);
    partner.clear();

    // Cell grid over the grains' extent (the walls bound it, but a grain may sit on a wall).
    double xmin = 1e300, xmax = -1e300, ymin = 1e300, ymax = -1e300;
    for (int i = 0; i < n; ++i) {
        xmin = std::min(xmin, grains.x[i].x);
        xmax = std::max(xmax, grains.x[i].x);
        ymin = std::min(ymin, grains.x[i].y);
        ymax = std::max(ymax, grains.x[i].y);
    }
    (void)box;
    // Cells at least as wide as the largest reach, so the 3x3 stencil sees every pair. A grain
    // far from the others (escaped, or a sparse scene) widens the cells rather than the grid.
    double cell = std::max(2.0 * rmax + skin_used, 1e-300);
    int nx = 1, ny = 1;
    if (n > 0) {
        const double max_cells = std::max(4.0 * n, 1024.0);
        double cx = (xmax - xmin) / cell + 1.0, cy = (ymax - ymin) / cell + 1.0;
        while (cx * cy > max_cells) {
            cell *= 2.0;
            cx = (xmax - xmin) / cell + 1.0;
            cy = (ymax - ymin) / cell + 1.0;
        }
        nx = static_cast<int>(cx);
        ny = static_cast<int>(cy);
    }
    cell_head_.assign(static_cast<std::size_t>(nx) * ny, -1);
    cell_next_.assign(n, -1);
    cell_of_grain.assign(n, 0);
    // Insert in reverse so that each cell's chain lists grains in increasing row order.
    for (int i = n - 1; i >= 0; --i) {
        const int cx = std::clamp(static_cast<int>((grains.x[i].x - xmin) / cell), 0, nx - 1);
        const int cy = std::clamp(static_cast<int>((grains.x[i].y - ymin) / cell), 0, ny - 1);
        const int c = cy * nx + cx;
        cell_of_grain[i] = c;
        cell_next_[i] = cell_head_[c];
        cell_head_[c] = i;
    }

    previous_index.clear();
    for (int i = 0; i < n; ++i) {
        first[i] = static_cast<int>(partner.size());
        const int cx = cell_of_grain[i] % nx, cy = cell_of_grain[i] / nx;
        const Vec2 xi = grains.x[i];
        const double ri = bounding_radius[i] + skin_used;
        const std::size_t begin = partner.size();
        for (int dy = -1; dy <= 1; ++dy) {
            const int yy = cy + dy;
            if (yy < 0 || yy >= ny) continue;
            for (int dx = -1; dx <= 1; ++dx) {
                const int xx = cx + dx;
                if (xx < 0 || xx >= nx) continue;
                for (int j = cell_head_[yy * nx + xx]; j >= 0; j = cell_next_[j]) {
                    if (j <= i) continue;
                    const double reach = ri + bounding_radius[j];
                    if (norm2(grains.x[j] - xi) < reach * reach) partner.push_back(j);
                }
            }
        }
        // Sorted partners: a deterministic order independent of the cell layout.
        std::sort(partner.begin() + static_cast<std::ptrdiff_t>(begin), partner.end());
        // Match each new pair with the previous list so that springs survive the rebuild.
        const bool had_old = i + 1 < static_cast<int>(old_first_.size());
        for (std::size_t p = begin; p < partner.size(); ++p) {
            int found = -1;
            if (had_old) {
                const auto lo = old_partner_.begin() + old_first_[i];
                const auto hi = old_partner_.begin() + old_first_[i + 1];
                const auto it = std::lower_bound(lo, hi, partner[p]);
                if (it != hi && *it == partner[p])
                    found = static_cast<int>(it - old_partner_.begin());
            }
            previous_index.push_back(found);
        }
    }
    first[n] = static_cast<int>(partner.size());

    x_at_build_ = grains.x;
    size_at_build_ = grains.size;
    radius_at_build_ = bounding_radius;
    valid_ = true;
    ++builds;
}

bool NeighborList::needs_rebuild(const Grains& grains, const Shapes& shapes, long long step) const {
    if (!valid_ || x_at_build_.size() != grains.count()) return true;
    const long long since = step - last_build_step;
    if (since < settings.delay) return false;
    if (settings.every > 1 && since % settings.every != 0) return false;
    if (!settings.check) return true;
    const std::size_t n = grains.count();
    double max_move2 = 0.0, max_growth = 0.0;
    const Vec2* x = grains.x.data();
    const Vec2* x0 = x_at_build_.data();
    for (std::size_t i = 0; i < n; ++i) max_move2 = std::max(max_move2, norm2(x[i] - x0[i]));
    // Sizes change only under grain expansion: look the shapes up only when some size did.
    if (!std::equal(grains.size.begin(), grains.size.end(), size_at_build_.begin()))
        for (std::size_t i = 0; i < n; ++i) {
            const double r = grains.size[i] * shapes[grains.shape[i]].bounding_radius;
            max_growth = std::max(max_growth, r - radius_at_build_[i]);
        }
    return 2.0 * (std::sqrt(max_move2) + max_growth) > skin_used;
}

} // namespace granula
