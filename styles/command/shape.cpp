// shape NAME disc
// shape NAME clump x1 y1 r1 x2 y2 r2 ...        body-frame discs (recentred on the union's
// centroid) shape NAME trimer alpha A                     the study's three-disc clump, ex-circle
// radius 1 shape NAME polygon x1 y1 x2 y2 x3 y3 ...      convex, any orientation (stored CCW) shape
// NAME hexagon alpha A                    the study's hexagon, ex-circle radius 1 A grain of this
// shape and size s has all lengths multiplied by s (create_grains ... size s).
#include "api/Command.h"
#include "input/Interpreter.h"
#include "run/Simulation.h"

#include <fmt/format.h>

namespace granula {
namespace {
double alpha_of(const Args& args) {
    require_args(args, 4, "shape NAME " + args[1] + " alpha A");
    if (args[2] != "alpha") unknown_keyword(args[2], "shape " + args[1], "alpha");
    return parse_double(args[3], "alpha");
}

void shape_command(Interpreter& in, const Args& args) {
    require_args(args, 2, "shape NAME disc|clump|trimer|polygon|hexagon args");
    Simulation& sim = in.sim();
    Shapes& shapes = sim.shapes;
    const std::string& name = args[0];
    if (shapes.find(name) >= 0) throw InputError("Reuse of shape name '" + name + "'");
    const std::string& kind = args[1];
    int row;
    if (kind == "disc") {
        row = shapes.add_disc(name);
        shapes.at(row).inradius = 1.0;
    } else if (kind == "trimer") {
        row = shapes.add_trimer(name, alpha_of(args));
    } else if (kind == "hexagon") {
        row = shapes.add_hexagon(name, alpha_of(args));
    } else if (kind == "clump") {
        if (args.size() < 5 || (args.size() - 2) % 3 != 0)
            throw InputError("shape " + name + " clump: expected triples x y r");
        std::vector<Vec2> c;
        std::vector<double> r;
        for (std::size_t k = 2; k + 2 < args.size(); k += 3) {
            c.push_back({parse_double(args[k], "x"), parse_double(args[k + 1], "y")});
            r.push_back(parse_double(args[k + 2], "r"));
        }
        row = shapes.add_clump(name, c, r);
    } else if (kind == "polygon") {
        if (args.size() < 8 || (args.size() - 2) % 2 != 0)
            throw InputError("shape " + name + " polygon: expected at least 3 pairs x y");
        std::vector<Vec2> v;
        for (std::size_t k = 2; k + 1 < args.size(); k += 2)
            v.push_back({parse_double(args[k], "x"), parse_double(args[k + 1], "y")});
        row = shapes.add_polygon(name, v);
    } else {
        throw InputError("Unknown shape kind '" + kind +
                         "'. Valid shape kinds are: disc clump trimer polygon hexagon");
    }
    const ShapeInfo& s = shapes[row];
    in.output().both(
        fmt::format("Shape {}: area {:.8g}, polar moment {:.8g}, bounding radius {:.8g}\n", name,
                    s.area, s.polar_moment, s.bounding_radius));
}
} // namespace
} // namespace granula

GRANULA_COMMAND("shape", granula::shape_command);
