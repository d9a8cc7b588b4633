#include "output/Outline.h"

#include "grains/Shapes.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace granula {

namespace {

constexpr double two_pi = 2.0 * std::numbers::pi;

struct Arc {
    Vec2 c;
    double r = 0, a = 0, b = 0; ///< from angle a to angle b > a, counter-clockwise
    Vec2 at(double t) const { return c + r * Vec2{std::cos(t), std::sin(t)}; }
};

/// The arcs of disc i that no other disc covers (empty when disc i is hidden).
void uncovered_arcs(std::span<const Vec2> centres, std::span<const double> radii, std::size_t i,
                    std::vector<Arc>& arcs) {
    const double ri = radii[i];
    std::vector<std::pair<double, double>> covered; // angular intervals in [0, 2 pi]
    for (std::size_t j = 0; j < centres.size(); ++j) {
        if (j == i) continue;
        const Vec2 dc = centres[j] - centres[i];
        const double dist = norm(dc), rj = radii[j];
        if (dist <= 1e-14 * ri && std::abs(ri - rj) <= 1e-14 * ri) {
            if (j < i) return; // identical discs: the first one draws the outline
            continue;
        }
        if (dist + ri <= rj) return; // inside disc j
        if (dist >= ri + rj || dist + rj <= ri) continue;
        const double half =
            std::acos(std::clamp((ri * ri + dist * dist - rj * rj) / (2.0 * ri * dist), -1.0, 1.0));
        const double lo = std::fmod(std::atan2(dc.y, dc.x) - half + 2.0 * two_pi, two_pi);
        const double hi = lo + 2.0 * half;
        if (hi > two_pi) {
            covered.push_back({lo, two_pi});
            covered.push_back({0.0, hi - two_pi});
        } else {
            covered.push_back({lo, hi});
        }
    }
    if (covered.empty()) {
        arcs.push_back({centres[i], ri, 0.0, two_pi});
        return;
    }
    std::sort(covered.begin(), covered.end());
    std::vector<Arc> own;
    double start = 0.0;
    for (const auto& [lo, hi] : covered) {
        if (lo > start) own.push_back({centres[i], ri, start, lo});
        start = std::max(start, hi);
    }
    if (start < two_pi) own.push_back({centres[i], ri, start, two_pi});
    // An arc through angle 0 came out in two pieces: [s, 2 pi] and [0, e] become [s, 2 pi + e].
    if (own.size() >= 2 && own.front().a == 0.0 && own.back().b == two_pi) {
        own.back().b = two_pi + own.front().b;
        own.erase(own.begin());
    }
    for (const Arc& arc : own)
        if (arc.b - arc.a > 1e-12) arcs.push_back(arc);
}

} // namespace

double signed_area(std::span<const Vec2> loop) {
    double a2 = 0.0;
    const std::size_t n = loop.size();
    for (std::size_t k = 0; k < n; ++k) a2 += cross(loop[k], loop[(k + 1) % n]);
    return 0.5 * a2;
}

std::vector<std::vector<Vec2>> union_of_discs_outline(std::span<const Vec2> centres,
                                                      std::span<const double> radii, int segments) {
    segments = std::max(segments, 3);
    std::vector<Arc> arcs;
    for (std::size_t i = 0; i < centres.size(); ++i) uncovered_arcs(centres, radii, i, arcs);
    // Walking the union's boundary counter-clockwise, each arc ends where another one starts.
    const std::size_t n = arcs.size();
    std::vector<std::size_t> next(n);
    for (std::size_t k = 0; k < n; ++k) {
        const Vec2 end = arcs[k].at(arcs[k].b);
        double best = 1e300;
        for (std::size_t m = 0; m < n; ++m) {
            const double d = norm2(arcs[m].at(arcs[m].a) - end);
            if (d < best) best = d, next[k] = m;
        }
    }
    std::vector<std::vector<Vec2>> loops;
    std::vector<bool> used(n, false);
    for (std::size_t first = 0; first < n; ++first) {
        if (used[first]) continue;
        std::vector<Vec2> loop;
        for (std::size_t k = first; !used[k]; k = next[k]) {
            used[k] = true;
            const Arc& arc = arcs[k];
            const double span = arc.b - arc.a;
            const int chords =
                std::max(1, static_cast<int>(std::ceil(span * segments / two_pi - 1e-9)));
            for (int c = 0; c < chords; ++c) loop.push_back(arc.at(arc.a + span * c / chords));
        }
        if (loop.size() >= 3) loops.push_back(std::move(loop));
    }
    return loops;
}

std::vector<std::vector<Vec2>> shape_outline(const Shapes& shapes, int shape, int segments) {
    const ShapeInfo& s = shapes[static_cast<std::size_t>(shape)];
    const auto first = static_cast<std::size_t>(s.first);
    const auto count = static_cast<std::size_t>(s.count);
    if (s.kind == ShapeKind::polygon)
        return {
            std::vector<Vec2>(shapes.vertex.begin() + static_cast<std::ptrdiff_t>(first),
                              shapes.vertex.begin() + static_cast<std::ptrdiff_t>(first + count))};
    return union_of_discs_outline(std::span(shapes.member_centre).subspan(first, count),
                                  std::span(shapes.member_radius).subspan(first, count), segments);
}

} // namespace granula
