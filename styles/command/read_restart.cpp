// read_restart FILE: loads a restart file written by write_restart or restart into an empty scene
// (before create_box); the file's fixes, computes, pair style and coefficients come back with it.
// A file that is not a restart file, of another format version, truncated or corrupted is refused
// with an error saying which, and nothing is loaded.
#include "api/Command.h"
#include "input/Interpreter.h"
#include "restart/Restart.h"
#include "run/Simulation.h"

#include <fmt/format.h>

namespace granula {
namespace {
void read_restart_command(Interpreter& in, const Args& args) {
    require_args(args, 1, "read_restart FILE");
    if (args.size() > 1)
        throw InputError("Illegal read_restart command: unexpected '" + args[1] +
                         "' (read_restart FILE)");
    Simulation& sim = in.sim();
    restart::read_file(sim, args[0]);
    in.output().both(fmt::format("Read restart file {}: step {}, {} grains, {} shapes, {} fixes, "
                                 "{} computes\n",
                                 args[0], sim.step, sim.grains.count(), sim.shapes.count(),
                                 sim.fixes.size(), sim.computes.size()));
}
} // namespace
} // namespace granula

GRANULA_COMMAND("read_restart", granula::read_restart_command);
