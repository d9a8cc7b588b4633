// create_box REGION [walls xlo xhi ylo yhi]   (LAMMPS's "create_box N REGION" is accepted too)
// Makes the box of the scene from a block region, with rigid walls on the sides named after
// `walls` (all four by default). Walls are infinite-mass lines that fixes may move.
#include "api/Command.h"
#include "input/Interpreter.h"
#include "run/Simulation.h"

namespace granula {
namespace {
void create_box_command(Interpreter& in, const Args& args_in) {
    Args args = args_in;
    require_args(args, 1, "create_box REGION [walls xlo xhi ylo yhi]");
    Simulation& sim = in.sim();
    if (sim.box.defined) throw InputError("Cannot create_box after the box is already defined");
    // LAMMPS form: create_box 1 REGION
    if (args.size() >= 2 && !sim.regions.count(args[0]) && sim.regions.count(args[1]))
        args.erase(args.begin());
    auto it = sim.regions.find(args[0]);
    if (it == sim.regions.end())
        throw InputError("Create_box region '" + args[0] + "' does not exist");
    const Region& r = it->second;
    bool walls[4] = {true, true, true, true};
    if (args.size() > 1) {
        if (args[1] != "walls") unknown_keyword(args[1], "create_box", "walls");
        for (bool& w : walls) w = false;
        for (std::size_t k = 2; k < args.size(); ++k) {
            const int side = Box::side_from_name(args[k]);
            if (side < 0)
                throw InputError("Unknown wall '" + args[k] +
                                 "'. Valid walls are: xlo xhi ylo yhi");
            walls[side] = true;
        }
    }
    Box& box = sim.box;
    box.wall[xlo].position = r.xlo;
    box.wall[xhi].position = r.xhi;
    box.wall[ylo].position = r.ylo;
    box.wall[yhi].position = r.yhi;
    for (int s = 0; s < 4; ++s) box.wall[s].exists = walls[s];
    box.defined = true;
    in.output().both("Created box = (" + args[0] + ") with walls:");
    for (int s = 0; s < 4; ++s)
        if (walls[s]) in.output().both(std::string(" ") + Box::name(s));
    in.output().both("\n");
}
} // namespace
} // namespace granula

GRANULA_COMMAND("create_box", granula::create_box_command);
