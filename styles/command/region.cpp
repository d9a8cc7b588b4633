// region ID block xlo xhi ylo yhi [zlo zhi]   |   region ID delete
#include "api/Command.h"
#include "input/Interpreter.h"
#include "run/Simulation.h"

namespace granula {
namespace {
void region_command(Interpreter& in, const Args& args) {
    require_args(args, 2, "region ID block xlo xhi ylo yhi");
    Simulation& sim = in.sim();
    if (args[1] == "delete") {
        if (!sim.regions.erase(args[0]))
            throw InputError("Delete region '" + args[0] + "' does not exist");
        return;
    }
    if (args[1] != "block")
        throw InputError("Unknown region style '" + args[1] + "'. Valid region styles are: block");
    if (args.size() != 6 && args.size() != 8)
        throw InputError("Illegal region block command: expected xlo xhi ylo yhi [zlo zhi]");
    Region r{parse_double(args[2], "xlo"), parse_double(args[3], "xhi"),
             parse_double(args[4], "ylo"), parse_double(args[5], "yhi")};
    if (!(r.xhi > r.xlo) || !(r.yhi > r.ylo))
        throw InputError("Illegal region block: xhi must exceed xlo and yhi exceed ylo");
    if (sim.regions.count(args[0])) throw InputError("Reuse of region ID '" + args[0] + "'");
    sim.regions[args[0]] = r;
}
} // namespace
} // namespace granula

GRANULA_COMMAND("region", granula::region_command);
