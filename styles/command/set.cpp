// set group G | grain TAG   keyword value ...
// keywords: x y angle vx vy omega mu (friction override, -1 restores the pair's) density size
#include "api/Command.h"
#include "input/Interpreter.h"
#include "run/Simulation.h"

#include <cmath>
#include <fmt/format.h>

namespace granula {
namespace {
void set_command(Interpreter& in, const Args& args) {
    require_args(args, 4, "set group G|grain TAG keyword value ...");
    Simulation& sim = in.sim();
    Grains& g = sim.grains;
    std::vector<std::size_t> rows;
    if (args[0] == "group") {
        const std::uint32_t bit = sim.groups.bit(args[1]);
        for (std::size_t i = 0; i < g.count(); ++i)
            if (g.mask[i] & bit) rows.push_back(i);
    } else if (args[0] == "grain" || args[0] == "atom") {
        const long long tag = parse_int(args[1], "set grain");
        for (std::size_t i = 0; i < g.count(); ++i)
            if (g.tag[i] == tag) rows.push_back(i);
        if (rows.empty()) throw InputError("set grain: no grain with id " + args[1]);
    } else {
        throw InputError("Unknown set style '" + args[0] + "'. Valid set styles are: group grain");
    }
    bool moved = false;
    for (std::size_t k = 2; k < args.size(); k += 2) {
        if (k + 1 >= args.size()) throw InputError("Missing value after '" + args[k] + "'");
        const std::string& w = args[k];
        const double v = parse_double(args[k + 1], "set " + w);
        for (std::size_t i : rows) {
            if (w == "x")
                g.x[i].x = v, moved = true;
            else if (w == "y")
                g.x[i].y = v, moved = true;
            else if (w == "angle")
                g.theta[i] = v * M_PI / 180.0;
            else if (w == "vx")
                g.v[i].x = v;
            else if (w == "vy")
                g.v[i].y = v;
            else if (w == "omega")
                g.omega[i] = v;
            else if (w == "mu")
                g.mu[i] = v;
            else if (w == "density" || w == "size") {
                if (!(v > 0)) throw InputError("set " + w + " must be positive");
                const ShapeInfo& s = sim.shapes[g.shape[i]];
                if (w == "density")
                    g.density[i] = v;
                else
                    g.size[i] = v, moved = true;
                g.mass[i] = g.density[i] * s.area * g.size[i] * g.size[i];
                g.inertia[i] = g.density[i] * s.polar_moment * std::pow(g.size[i], 4);
            } else
                unknown_keyword(w, "set", "x y angle vx vy omega mu density size");
        }
    }
    if (moved && sim.box.defined) {
        const Box& b = sim.box;
        for (std::size_t i : rows) {
            const Vec2 p = g.x[i];
            if (!(p.x >= b.wall[xlo].position && p.x <= b.wall[xhi].position &&
                  p.y >= b.wall[ylo].position && p.y <= b.wall[yhi].position))
                throw InputError(fmt::format(
                    "set: grain {} at ({:.6g}, {:.6g}) is outside the box [{:.6g}, {:.6g}] x "
                    "[{:.6g}, {:.6g}]",
                    g.tag[i], p.x, p.y, b.wall[xlo].position, b.wall[xhi].position,
                    b.wall[ylo].position, b.wall[yhi].position));
        }
    }
    in.output().both(fmt::format("Setting grain values ...\n  {} settings made\n", rows.size()));
}
} // namespace
} // namespace granula

GRANULA_COMMAND("set", granula::set_command);
