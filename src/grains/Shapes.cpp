#include "grains/Shapes.h"

#include "core/Error.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace granula {

namespace {

constexpr double pi = std::numbers::pi;

// Integrals along one circular arc c + r (cos t, sin t), t in [a, b], of the three boundary forms
// whose Green's-theorem areas give A, the first moments and the polar moment. Gauss-Legendre
// quadrature on sub-arcs of at most pi/16: the integrands are trigonometric polynomials of degree
// <= 4, so 12 nodes per sub-arc are exact to rounding.
struct ArcIntegrals {
    double area = 0, mx = 0, my = 0, j = 0;
};

void add_arc(ArcIntegrals& acc, Vec2 c, double r, double a, double b) {
    static constexpr double node[6] = {0.1252334085114689, 0.3678314989981802, 0.5873179542866175,
                                       0.7699026741943047, 0.9041172563704749, 0.9815606342467192};
    static constexpr double weight[6] = {0.2491470458134028, 0.2334925365383548,
                                         0.2031674267230659, 0.1600783285433462,
                                         0.1069393259953184, 0.0471753363865118};
    const int pieces = std::max(1, static_cast<int>(std::ceil((b - a) / (pi / 16))));
    const double h = (b - a) / pieces;
    for (int p = 0; p < pieces; ++p) {
        const double mid = a + (p + 0.5) * h;
        for (int k = 0; k < 12; ++k) {
            const double u = (k < 6 ? -node[k] : node[k - 6]);
            const double w = weight[k < 6 ? k : k - 6] * 0.5 * h;
            const double t = mid + 0.5 * h * u;
            const double ct = std::cos(t), st = std::sin(t);
            const double x = c.x + r * ct, y = c.y + r * st;
            const double dx = -r * st, dy = r * ct; // d(point)/dt
            acc.area += w * 0.5 * (x * dy - y * dx);
            acc.mx += w * 0.5 * x * x * dy;                       // int x dA = oint x^2/2 dy
            acc.my += -w * 0.5 * y * y * dx;                      // int y dA = -oint y^2/2 dx
            acc.j += w * (x * x * x * dy - y * y * y * dx) / 3.0; // int (x^2+y^2) dA
        }
    }
}

} // namespace

AreaMoments union_of_discs_moments(const std::vector<Vec2>& centres,
                                   const std::vector<double>& radii) {
    ArcIntegrals acc;
    const std::size_t n = centres.size();
    for (std::size_t i = 0; i < n; ++i) {
        const double ri = radii[i];
        bool hidden = false;
        std::vector<std::pair<double, double>> covered; // angular intervals of disc i's outline
        for (std::size_t j = 0; j < n && !hidden; ++j) {
            if (j == i) continue;
            const Vec2 dc = centres[j] - centres[i];
            const double dist = norm(dc), rj = radii[j];
            // Identical discs: only the first one keeps its outline.
            if (dist <= 1e-14 * ri && std::abs(ri - rj) <= 1e-14 * ri) {
                hidden = j < i;
                continue;
            }
            if (dist + ri <= rj) {
                hidden = true;
                break;
            } // disc i inside disc j
            if (dist >= ri + rj || dist + rj <= ri) continue;
            const double centre_angle = std::atan2(dc.y, dc.x);
            const double half = std::acos(
                std::clamp((ri * ri + dist * dist - rj * rj) / (2.0 * ri * dist), -1.0, 1.0));
            double lo = centre_angle - half, hi = centre_angle + half;
            // Normalise to [0, 2pi), splitting an interval that wraps.
            lo = std::fmod(lo + 4 * pi, 2 * pi);
            hi = lo + 2 * half;
            if (hi > 2 * pi) {
                covered.push_back({lo, 2 * pi});
                covered.push_back({0.0, hi - 2 * pi});
            } else {
                covered.push_back({lo, hi});
            }
        }
        if (hidden) continue;
        std::sort(covered.begin(), covered.end());
        double start = 0.0;
        for (const auto& [lo, hi] : covered) {
            if (lo > start) add_arc(acc, centres[i], ri, start, lo);
            start = std::max(start, hi);
        }
        if (start < 2 * pi) add_arc(acc, centres[i], ri, start, 2 * pi);
    }
    AreaMoments out;
    out.area = acc.area;
    out.centroid = {acc.mx / acc.area, acc.my / acc.area};
    out.polar_moment = acc.j - acc.area * norm2(out.centroid);
    return out;
}

AreaMoments polygon_moments(const std::vector<Vec2>& v) {
    double a2 = 0, cx = 0, cy = 0, j = 0;
    const std::size_t n = v.size();
    for (std::size_t k = 0; k < n; ++k) {
        const Vec2 p = v[k], q = v[(k + 1) % n];
        const double c = cross(p, q);
        a2 += c;
        cx += (p.x + q.x) * c;
        cy += (p.y + q.y) * c;
        j += c * (dot(p, p) + dot(p, q) + dot(q, q));
    }
    AreaMoments out;
    out.area = 0.5 * a2;
    out.centroid = {cx / (3.0 * a2), cy / (3.0 * a2)};
    out.polar_moment = j / 12.0 - out.area * norm2(out.centroid);
    return out;
}

TrimerGeometry trimer_geometry(double alpha) {
    TrimerGeometry g;
    g.d = alpha * (2.0 - alpha) / (1.0 + alpha);
    g.r = 1.0 - g.d;
    const double under = g.r * g.r - 0.75 * g.d * g.d;
    g.inradius = 0.5 * g.d + std::sqrt(std::max(0.0, under));
    return g;
}

int Shapes::add_disc(const std::string& name) {
    return add_clump(name, {Vec2{}}, {1.0}, 0.0);
}

int Shapes::add_clump(const std::string& name, std::vector<Vec2> centres, std::vector<double> radii,
                      double alpha) {
    if (centres.empty() || centres.size() != radii.size())
        throw InputError("Shape '" + name + "': a clump needs one radius per disc");
    for (double r : radii)
        if (!(r > 0.0)) throw InputError("Shape '" + name + "': disc radii must be positive");
    const AreaMoments m = union_of_discs_moments(centres, radii);
    for (auto& c : centres) c -= m.centroid;
    ShapeInfo s;
    s.name = name;
    s.kind = centres.size() == 1 ? ShapeKind::disc : ShapeKind::clump;
    s.alpha = alpha;
    s.area = m.area;
    s.polar_moment = m.polar_moment;
    s.first = static_cast<int>(member_centre.size());
    s.count = static_cast<int>(centres.size());
    for (std::size_t k = 0; k < centres.size(); ++k) {
        s.bounding_radius = std::max(s.bounding_radius, norm(centres[k]) + radii[k]);
        member_centre.push_back(centres[k]);
        member_radius.push_back(radii[k]);
    }
    s.inradius = centres.size() == 1 ? radii[0] : 0.0;
    info_.push_back(s);
    return static_cast<int>(info_.size()) - 1;
}

int Shapes::add_trimer(const std::string& name, double alpha) {
    if (!(alpha >= 0.0 && alpha <= 0.5))
        throw InputError("Shape '" + name + "': clump alpha must lie in [0, 0.5], got " +
                         std::to_string(alpha));
    if (alpha == 0.0) {
        int row = add_disc(name);
        info_[row].inradius = 1.0;
        return row;
    }
    const TrimerGeometry g = trimer_geometry(alpha);
    std::vector<Vec2> centres;
    for (int k = 0; k < 3; ++k) {
        const double a = 2.0 * pi * k / 3.0;
        centres.push_back({g.d * std::cos(a), g.d * std::sin(a)});
    }
    int row = add_clump(name, centres, {g.r, g.r, g.r}, alpha);
    info_[row].inradius = g.inradius;
    return row;
}

int Shapes::add_polygon(const std::string& name, std::vector<Vec2> v, double alpha) {
    const std::size_t n = v.size();
    if (n < 3) throw InputError("Shape '" + name + "': a polygon needs at least 3 vertices");
    AreaMoments m = polygon_moments(v);
    if (m.area < 0) { // clockwise: reverse
        std::reverse(v.begin(), v.end());
        m = polygon_moments(v);
    }
    double scale = 0;
    for (const auto& p : v) scale = std::max(scale, norm(p - m.centroid));
    if (!(m.area > 1e-12 * scale * scale))
        throw InputError("Shape '" + name + "': the polygon is degenerate (zero area)");
    for (std::size_t k = 0; k < n; ++k) {
        const Vec2 e0 = v[(k + 1) % n] - v[k], e1 = v[(k + 2) % n] - v[(k + 1) % n];
        if (norm(e0) < 1e-6 * scale)
            throw InputError("Shape '" + name + "': edge " + std::to_string(k + 1) +
                             " is shorter than 1e-6 of the polygon's radius");
        if (cross(e0, e1) <= 1e-12 * scale * scale)
            throw InputError("Shape '" + name + "': the polygon is not strictly convex at vertex " +
                             std::to_string((k + 1) % n + 1));
    }
    for (auto& p : v) p -= m.centroid;
    ShapeInfo s;
    s.name = name;
    s.kind = ShapeKind::polygon;
    s.alpha = alpha;
    s.area = m.area;
    s.polar_moment = m.polar_moment;
    s.first = static_cast<int>(vertex.size());
    s.count = static_cast<int>(n);
    s.inradius = 1e300;
    for (std::size_t k = 0; k < n; ++k) {
        const Vec2 p = v[k], q = v[(k + 1) % n];
        const Vec2 e = q - p;
        const double len = norm(e);
        const Vec2 normal{e.y / len, -e.x / len};
        vertex.push_back(p);
        edge_normal.push_back(normal);
        edge_length.push_back(len);
        s.bounding_radius = std::max(s.bounding_radius, norm(p));
        s.inradius = std::min(s.inradius, dot(normal, p));
    }
    info_.push_back(s);
    return static_cast<int>(info_.size()) - 1;
}

int Shapes::add_hexagon(const std::string& name, double alpha) {
    const double lo = 1.0 - std::sqrt(3.0) / 2.0;
    if (!(alpha >= lo - 1e-12 && alpha <= 0.5))
        throw InputError("Shape '" + name +
                         "': hexagon alpha must lie in [1 - sqrt(3)/2, 0.5] = "
                         "[0.1340, 0.5], got " +
                         std::to_string(alpha));
    const double beta = pi / 3.0 - std::acos(std::clamp(1.0 - alpha, -1.0, 1.0));
    // Just below alpha = 0.5 the short edges (2 sin beta) fall under add_polygon's degenerate-edge
    // limit (1e-6 of the radius): the shape is then the triangle, whose area is 3 sqrt(3) (0.5 -
    // alpha) < 2e-6 below the near-hexagon's.
    const bool triangle = 2.0 * std::sin(beta) < 1e-6;
    std::vector<Vec2> v;
    for (int k = 0; k < 3; ++k) {
        const double c = 2.0 * pi * k / 3.0;
        if (!triangle) {
            v.push_back({std::cos(c - beta), std::sin(c - beta)});
            v.push_back({std::cos(c + beta), std::sin(c + beta)});
        } else {
            v.push_back({std::cos(c), std::sin(c)}); // alpha = 0.5: a true triangle
        }
    }
    return add_polygon(name, v, alpha);
}

int Shapes::find(const std::string& name) const {
    for (std::size_t k = 0; k < info_.size(); ++k)
        if (info_[k].name == name) return static_cast<int>(k);
    return -1;
}

int Shapes::max_features() const {
    int n = 0;
    for (const auto& s : info_) n = std::max(n, s.count);
    return n;
}

bool Shapes::has_kind(ShapeKind kind) const {
    return std::any_of(info_.begin(), info_.end(),
                       [&](const ShapeInfo& s) { return s.kind == kind; });
}

} // namespace granula
