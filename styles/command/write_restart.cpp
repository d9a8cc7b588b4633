// write_restart FILE: the whole state in a binary restart file (src/restart/Restart.h), written
// atomically; `*` in FILE is replaced by the step. read_restart FILE continues from it exactly.
#include "api/Command.h"
#include "input/Interpreter.h"
#include "restart/Restart.h"
#include "run/Simulation.h"

#include <fmt/format.h>

namespace granula {
namespace {
void write_restart_command(Interpreter& in, const Args& args) {
    require_args(args, 1, "write_restart FILE");
    if (args.size() > 1)
        throw InputError("Illegal write_restart command: unexpected '" + args[1] +
                         "' (write_restart FILE)");
    Simulation& sim = in.sim();
    if (!sim.box.defined) throw InputError("Write_restart command before the box is defined");
    const std::string name = restart::expand_step(args[0], sim.step);
    restart::write_file(sim, name);
    in.output().both(fmt::format("Wrote restart file {} at step {}\n", name, sim.step));
}
} // namespace
} // namespace granula

GRANULA_COMMAND("write_restart", granula::write_restart_command);
