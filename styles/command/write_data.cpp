// write_data FILE: a text snapshot of the box, the shapes and the grains (positions, sizes,
// orientations, velocities) in the format read_data reads (doc/commands/write_data.md), written
// atomically; `*` in FILE is replaced by the step. Numbers are printed with 17 significant
// digits, so that reading the file back gives the same doubles.
#include "api/Command.h"
#include "grains/FiniteState.h"
#include "input/Interpreter.h"
#include "output/AtomicFile.h"
#include "restart/Restart.h"
#include "run/Simulation.h"

#include <fmt/format.h>

namespace granula {
namespace {
const char* kind_name(ShapeKind kind) {
    switch (kind) {
    case ShapeKind::disc:
        return "disc";
    case ShapeKind::clump:
        return "clump";
    default:
        return "polygon";
    }
}

void write_data_command(Interpreter& in, const Args& args) {
    require_args(args, 1, "write_data FILE");
    if (args.size() > 1)
        throw InputError("Illegal write_data command: unexpected '" + args[1] +
                         "' (write_data FILE)");
    const Simulation& sim = in.sim();
    if (!sim.box.defined) throw InputError("Write_data command before the box is defined");
    if (const std::string broken = non_finite_state(sim.box, sim.grains); !broken.empty())
        throw RunError(
            fmt::format("Cannot write data file '{}' at step {}: {}", args[0], sim.step, broken));
    const Box& box = sim.box;
    const Shapes& shapes = sim.shapes;
    const Grains& g = sim.grains;
    std::string text =
        fmt::format("# Granula data file: step {}, time {:.17g}\n\n", sim.step, sim.time);
    text += fmt::format("{} grains\n{} shapes\n", g.count(), shapes.count());
    text +=
        fmt::format("{:.17g} {:.17g} xlo xhi\n", box.wall[xlo].position, box.wall[xhi].position);
    text +=
        fmt::format("{:.17g} {:.17g} ylo yhi\n", box.wall[ylo].position, box.wall[yhi].position);
    text += "walls";
    int walls = 0;
    for (int s = 0; s < 4; ++s)
        if (box.wall[s].exists) {
            text += std::string(" ") + Box::name(s);
            ++walls;
        }
    text += walls ? "\n" : " none\n";

    text += "\nShapes\n\n# id name kind alpha count, then one line per member (x y r) or vertex "
            "(x y), unit scale, body frame\n";
    for (std::size_t s = 0; s < shapes.count(); ++s) {
        const ShapeInfo& info = shapes[s];
        text += fmt::format("{} {} {} {:.17g} {}\n", s + 1, info.name, kind_name(info.kind),
                            info.alpha, info.count);
        for (int k = info.first; k < info.first + info.count; ++k) {
            if (info.kind == ShapeKind::polygon)
                text += fmt::format("{:.17g} {:.17g}\n", shapes.vertex[k].x, shapes.vertex[k].y);
            else
                text += fmt::format("{:.17g} {:.17g} {:.17g}\n", shapes.member_centre[k].x,
                                    shapes.member_centre[k].y, shapes.member_radius[k]);
        }
    }
    text += "\nGrains\n\n# tag shape size density x y theta mu (mu < 0: the pair's)\n";
    for (std::size_t i = 0; i < g.count(); ++i)
        text += fmt::format("{} {} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g}\n", g.tag[i],
                            g.shape[i] + 1, g.size[i], g.density[i], g.x[i].x, g.x[i].y, g.theta[i],
                            g.mu[i]);
    text += "\nVelocities\n\n# tag vx vy omega\n";
    for (std::size_t i = 0; i < g.count(); ++i)
        text +=
            fmt::format("{} {:.17g} {:.17g} {:.17g}\n", g.tag[i], g.v[i].x, g.v[i].y, g.omega[i]);
    const std::string name = restart::expand_step(args[0], sim.step);
    write_file_atomically(name, text);
    in.output().both(
        fmt::format("Wrote data file {}: {} grains, {} shapes\n", name, g.count(), shapes.count()));
}
} // namespace
} // namespace granula

GRANULA_COMMAND("write_data", granula::write_data_command);
