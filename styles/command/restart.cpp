// restart 0 | restart N FILE | restart N FILE1 FILE2: periodic checkpoints every N steps during
// runs (LAMMPS). One FILE: `*` is replaced by the step, or without `*` the step is appended
// (FILE.STEP). Two files: written alternately, each overwritten (atomically) in turn.
#include "api/Command.h"
#include "input/Interpreter.h"
#include "run/Simulation.h"

namespace granula {
namespace {
void restart_command(Interpreter& in, const Args& args) {
    const char* usage = "restart 0 | restart N FILE [FILE2]";
    require_args(args, 1, usage);
    auto& plan = in.sim().restart_schedule;
    const long long every = parse_int(args[0], "restart N");
    if (every < 0)
        throw InputError("Illegal restart command: N must be >= 0, got '" + args[0] + "'");
    if (every == 0) {
        if (args.size() > 1)
            throw InputError("Illegal restart command: unexpected '" + args[1] + "' after 0");
        plan = {};
        return;
    }
    if (args.size() < 2 || args.size() > 3)
        throw InputError(std::string("Illegal restart command: ") + usage);
    plan.every = every;
    plan.files.assign(args.begin() + 1, args.end());
    plan.next = 0;
    plan.last_step = -1;
}
} // namespace
} // namespace granula

GRANULA_COMMAND("restart", granula::restart_command);
