// create_grains N shape clump|hexagon|disc|NAME [alpha A] radius RM [area_ratio 9]
//               [density RHO] seed S [region R] [attempts M]
// create_grains single X Y shape NAME [size S] [angle DEG] [density RHO]
//
// The study's sample (doc/model/shapes.md): ex-circle AREAS uniform between pi RM^2 and area_ratio
// pi RM^2, i.e. R1 = RM sqrt(1 + (area_ratio - 1) u); orientation uniform; random placement without
// overlap of bounding circles inside the region (default: the box), largest grains first.
// The random numbers are drawn from mt19937_64 with our own uniform mapping: the same seed gives
// the same sample on every machine and compiler.
#include "api/Command.h"
#include "grains/Random.h"
#include "input/Interpreter.h"
#include "run/Simulation.h"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <limits>
#include <numbers>

namespace granula {
namespace {

constexpr double two_pi = 2.0 * std::numbers::pi;

int resolve_shape(Shapes& shapes, const std::string& kind, double alpha, bool has_alpha) {
    if (kind == "clump" || kind == "hexagon") {
        if (!has_alpha) throw InputError("create_grains shape " + kind + " needs alpha A");
        const std::string name = fmt::format("{}_{}", kind, alpha);
        const int row = shapes.find(name);
        if (row >= 0) return row;
        return kind == "clump" ? shapes.add_trimer(name, alpha) : shapes.add_hexagon(name, alpha);
    }
    if (kind == "disc") {
        const int row = shapes.find("disc");
        if (row >= 0) return row;
        const int r = shapes.add_disc("disc");
        shapes.at(r).inradius = 1.0;
        return r;
    }
    const int row = shapes.find(kind);
    if (row < 0)
        throw InputError("Unknown shape '" + kind +
                         "'. Use clump, hexagon, disc or a name defined by the shape command");
    return row;
}

int next_tag(const Grains& g) {
    int t = 0;
    for (int x : g.tag) t = std::max(t, x);
    return t + 1;
}

void add_grain(Simulation& sim, Vec2 x, double angle, int shape, double size, double density,
               int tag) {
    const ShapeInfo& s = sim.shapes[shape];
    const double m = density * s.area * size * size;
    const double I = density * s.polar_moment * size * size * size * size;
    sim.grains.add(x, angle, shape, size, density, m, I, tag);
}

void create_single(Interpreter& in, const Args& args) {
    require_args(args, 5, "create_grains single X Y shape NAME [size S] [angle DEG] [density RHO]");
    Simulation& sim = in.sim();
    const Vec2 x{parse_double(args[1], "x"), parse_double(args[2], "y")};
    if (args[3] != "shape") unknown_keyword(args[3], "create_grains single", "shape");
    double size = 1.0, angle = 0.0, density = 1.0, alpha = 0.0;
    bool has_alpha = false;
    for (std::size_t k = 5; k < args.size(); k += 2) {
        if (k + 1 >= args.size()) throw InputError("Missing value after '" + args[k] + "'");
        if (args[k] == "size")
            size = parse_double(args[k + 1], "size");
        else if (args[k] == "angle")
            angle = parse_double(args[k + 1], "angle") * std::numbers::pi / 180.0;
        else if (args[k] == "density")
            density = parse_double(args[k + 1], "density");
        else if (args[k] == "alpha")
            alpha = parse_double(args[k + 1], "alpha"), has_alpha = true;
        else
            unknown_keyword(args[k], "create_grains single", "size angle density alpha");
    }
    if (!(size > 0) || !(density > 0))
        throw InputError("create_grains: size and density must be positive");
    const int shape = resolve_shape(sim.shapes, args[4], alpha, has_alpha);
    if (sim.box.defined) {
        // As LAMMPS's create_atoms single, a grain outside the box is refused; here also one whose
        // bounding circle crosses a wall (it would start deep in that wall).
        const double r = size * sim.shapes[shape].bounding_radius;
        const double x0 = sim.box.wall[xlo].position, x1 = sim.box.wall[xhi].position;
        const double y0 = sim.box.wall[ylo].position, y1 = sim.box.wall[yhi].position;
        if (!(x.x - r >= x0 && x.x + r <= x1 && x.y - r >= y0 && x.y + r <= y1))
            throw InputError(fmt::format(
                "create_grains single: a grain at ({:.6g}, {:.6g}) with bounding radius {:.4g} is "
                "not inside the box [{:.6g}, {:.6g}] x [{:.6g}, {:.6g}]",
                x.x, x.y, r, x0, x1, y0, y1));
    }
    add_grain(sim, x, angle, shape, size, density, next_tag(sim.grains));
    sim.neighbors.invalidate();
}

void create_grains_command(Interpreter& in, const Args& args) {
    require_args(args, 1,
                 "create_grains N shape KIND ... | create_grains single X Y shape NAME ...");
    if (args[0] == "single") return create_single(in, args);
    Simulation& sim = in.sim();
    if (!sim.box.defined) throw InputError("Create_grains command before create_box");
    const long long count = parse_int(args[0], "create_grains N");
    if (count < 0) throw InputError("create_grains N must be >= 0");
    std::string kind;
    double alpha = 0, radius = -1, ratio = 9.0, density = 1.0;
    long long seed = -1, attempts = 100000;
    bool has_alpha = false;
    Region region{sim.box.wall[xlo].position, sim.box.wall[xhi].position,
                  sim.box.wall[ylo].position, sim.box.wall[yhi].position};
    for (std::size_t k = 1; k < args.size(); k += 2) {
        if (k + 1 >= args.size()) throw InputError("Missing value after '" + args[k] + "'");
        const std::string& w = args[k];
        const std::string& v = args[k + 1];
        if (w == "shape")
            kind = v;
        else if (w == "alpha")
            alpha = parse_double(v, "alpha"), has_alpha = true;
        else if (w == "radius")
            radius = parse_double(v, "radius");
        else if (w == "area_ratio")
            ratio = parse_double(v, "area_ratio");
        else if (w == "density")
            density = parse_double(v, "density");
        else if (w == "seed")
            seed = parse_int(v, "seed");
        else if (w == "attempts")
            attempts = parse_int(v, "attempts");
        else if (w == "region") {
            auto it = sim.regions.find(v);
            if (it == sim.regions.end())
                throw InputError("create_grains region '" + v + "' does not exist");
            region = it->second;
            const Box& b = sim.box;
            if (region.xlo >= b.wall[xhi].position || region.xhi <= b.wall[xlo].position ||
                region.ylo >= b.wall[yhi].position || region.yhi <= b.wall[ylo].position)
                throw InputError(fmt::format(
                    "create_grains: region '{}' [{:.6g}, {:.6g}] x [{:.6g}, {:.6g}] is wholly "
                    "outside the box [{:.6g}, {:.6g}] x [{:.6g}, {:.6g}]",
                    v, region.xlo, region.xhi, region.ylo, region.yhi, b.wall[xlo].position,
                    b.wall[xhi].position, b.wall[ylo].position, b.wall[yhi].position));
        } else
            unknown_keyword(w, "create_grains",
                            "shape alpha radius area_ratio density seed region attempts");
    }
    if (kind.empty()) throw InputError("create_grains needs 'shape KIND'");
    if (!(radius > 0)) throw InputError("create_grains needs 'radius RM' > 0");
    if (seed <= 0) throw InputError("create_grains needs 'seed S' > 0");
    if (!(ratio >= 1)) throw InputError("create_grains area_ratio must be >= 1");
    if (!(density > 0)) throw InputError("create_grains density must be positive");
    const int shape = resolve_shape(sim.shapes, kind, alpha, has_alpha);
    const double bound = sim.shapes[shape].bounding_radius;

    // Before any allocation: a count the 32-bit grain ids cannot number, or grains whose
    // smallest possible total area exceeds the region's (placements never overlap), is refused.
    const long long max_grains = std::numeric_limits<int>::max();
    if (count > max_grains - static_cast<long long>(sim.grains.count()))
        throw InputError(fmt::format(
            "create_grains {}: too many grains; with the {} already present the total would "
            "exceed {}, the largest count a grain id (32-bit) can number",
            count, sim.grains.count(), max_grains));
    const double region_area = (region.xhi - region.xlo) * (region.yhi - region.ylo);
    const double least_area =
        static_cast<double>(count) * std::numbers::pi * (radius * bound) * (radius * bound);
    if (least_area > region_area)
        throw InputError(fmt::format(
            "create_grains {}: too many grains for the region; their bounding circles (radius at "
            "least {:.4g}) cover at least {:.4g} m^2, {:.3g} times the region's {:.4g} m^2, and "
            "grains are placed without overlap",
            count, radius * bound, least_area, least_area / region_area, region_area));
    std::mt19937_64 rng(static_cast<std::uint64_t>(seed));
    const std::size_t n = static_cast<std::size_t>(count);
    std::vector<double> size(n), angle(n);
    for (std::size_t k = 0; k < n; ++k) {
        size[k] = radius * std::sqrt(1.0 + (ratio - 1.0) * uniform01(rng));
        angle[k] = two_pi * uniform01(rng);
    }
    // Largest first: the big grains are the hard ones to fit.
    std::vector<std::size_t> order(n);
    for (std::size_t k = 0; k < n; ++k) order[k] = k;
    std::stable_sort(order.begin(), order.end(), [&](auto a, auto b) { return size[a] > size[b]; });

    const double rmax = n ? size[order[0]] * bound : 0.0;
    Grains& g = sim.grains;
    double existing_rmax = 0;
    for (std::size_t i = 0; i < g.count(); ++i)
        existing_rmax = std::max(existing_rmax, g.size[i] * sim.shapes[g.shape[i]].bounding_radius);
    // Cells at least one grain diameter wide, and never more than about four per grain: tiny
    // grains in a large region would otherwise need a grid larger than memory.
    const double max_cells = 4.0 * static_cast<double>(n + g.count()) + 1024.0;
    const double cell =
        std::max(2.0 * std::max(rmax, existing_rmax) + 1e-12, std::sqrt(region_area / max_cells));
    const int nx = std::max(1, static_cast<int>((region.xhi - region.xlo) / cell) + 1);
    const int ny = std::max(1, static_cast<int>((region.yhi - region.ylo) / cell) + 1);
    std::vector<std::vector<std::pair<Vec2, double>>> cells(static_cast<std::size_t>(nx) * ny);
    auto cell_of = [&](Vec2 p) {
        const int cx = std::clamp(static_cast<int>((p.x - region.xlo) / cell), 0, nx - 1);
        const int cy = std::clamp(static_cast<int>((p.y - region.ylo) / cell), 0, ny - 1);
        return std::pair{cx, cy};
    };
    for (std::size_t i = 0; i < g.count(); ++i) {
        auto [cx, cy] = cell_of(g.x[i]);
        cells[cy * nx + cx].push_back({g.x[i], g.size[i] * sim.shapes[g.shape[i]].bounding_radius});
    }
    std::vector<Vec2> pos(n);
    double circle_area = 0;
    for (std::size_t q = 0; q < n; ++q) {
        const std::size_t k = order[q];
        const double r = size[k] * bound;
        circle_area += std::numbers::pi * r * r;
        const double x0 = region.xlo + r, x1 = region.xhi - r, y0 = region.ylo + r,
                     y1 = region.yhi - r;
        if (x1 < x0 || y1 < y0)
            throw InputError(fmt::format(
                "create_grains: a grain of radius {:.4g} does not fit in the region", r));
        bool placed = false;
        for (long long a = 0; a < attempts && !placed; ++a) {
            const Vec2 p{x0 + (x1 - x0) * uniform01(rng), y0 + (y1 - y0) * uniform01(rng)};
            auto [cx, cy] = cell_of(p);
            bool free = true;
            for (int dy = -1; dy <= 1 && free; ++dy)
                for (int dx = -1; dx <= 1 && free; ++dx) {
                    const int xx = cx + dx, yy = cy + dy;
                    if (xx < 0 || yy < 0 || xx >= nx || yy >= ny) continue;
                    for (const auto& [c, rc] : cells[yy * nx + xx])
                        if (norm2(c - p) < (r + rc) * (r + rc)) {
                            free = false;
                            break;
                        }
                }
            if (free) {
                pos[k] = p;
                cells[cy * nx + cx].push_back({p, r});
                placed = true;
            }
        }
        if (!placed)
            throw InputError(fmt::format(
                "create_grains: could not place grain {} of {} after {} attempts (bounding circles "
                "cover {:.3f} of the region): enlarge the box or lower N",
                q + 1, n, attempts,
                circle_area / ((region.xhi - region.xlo) * (region.yhi - region.ylo))));
    }
    // Rows in cell order (row-major over a grid of the largest size) for cache locality in the
    // contact loop; tags follow the rows.
    std::vector<std::size_t> rows(n);
    for (std::size_t k = 0; k < n; ++k) rows[k] = k;
    std::vector<long long> key(n);
    for (std::size_t k = 0; k < n; ++k) {
        auto [cx, cy] = cell_of(pos[k]);
        // Serpentine rows keep consecutive grains adjacent at row ends too.
        const int sx = (cy % 2 == 0) ? cx : nx - 1 - cx;
        key[k] = static_cast<long long>(cy) * nx + sx;
    }
    std::stable_sort(rows.begin(), rows.end(), [&](auto a, auto b) { return key[a] < key[b]; });
    int tag = next_tag(g);
    for (std::size_t k : rows) add_grain(sim, pos[k], angle[k], shape, size[k], density, tag++);
    sim.neighbors.invalidate();
    in.output().both(
        fmt::format("Created {} grains of shape {} (bounding circles cover {:.4f} of the region)\n",
                    n, sim.shapes[shape].name,
                    circle_area / ((region.xhi - region.xlo) * (region.yhi - region.ylo))));
}
} // namespace
} // namespace granula

GRANULA_COMMAND("create_grains", granula::create_grains_command);
