// compute ID GROUP STYLE args   |   uncompute ID   |   compute_modify ID keyword value ...
#include "api/Command.h"
#include "input/Interpreter.h"
#include "run/Simulation.h"

namespace granula {
namespace {
void compute_command(Interpreter& in, const Args& args) {
    require_args(args, 3, "compute ID group-ID style args");
    Simulation& sim = in.sim();
    sim.groups.bit(args[1]);
    const auto& make = ComputeRegistry::instance().get(args[2], "compute style");
    sim.add_compute(make(sim, args[0], args[1], Args(args.begin() + 3, args.end())));
}

void uncompute_command(Interpreter& in, const Args& args) {
    require_args(args, 1, "uncompute ID");
    in.sim().remove_compute(args[0]);
}

void compute_modify_command(Interpreter& in, const Args& args) {
    require_args(args, 2, "compute_modify ID keyword value ...");
    Compute* c = in.sim().find_compute(args[0]);
    if (!c) throw InputError("Could not find compute_modify ID '" + args[0] + "'");
    c->modify(Args(args.begin() + 1, args.end()));
}
} // namespace
} // namespace granula

GRANULA_COMMAND("compute", granula::compute_command);
GRANULA_COMMAND("uncompute", granula::uncompute_command);
GRANULA_COMMAND("compute_modify", granula::compute_modify_command);
