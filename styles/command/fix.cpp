// fix ID GROUP STYLE args   |   unfix ID   |   fix_modify ID keyword value ...
#include "api/Command.h"
#include "input/Interpreter.h"
#include "run/Simulation.h"

namespace granula {
namespace {
void fix_command(Interpreter& in, const Args& args) {
    require_args(args, 3, "fix ID group-ID style args");
    Simulation& sim = in.sim();
    sim.groups.bit(args[1]); // the group must exist
    const auto& make = FixRegistry::instance().get(args[2], "fix style");
    sim.add_fix(make(sim, args[0], args[1], Args(args.begin() + 3, args.end())));
}

void unfix_command(Interpreter& in, const Args& args) {
    require_args(args, 1, "unfix ID");
    in.sim().remove_fix(args[0]);
}

void fix_modify_command(Interpreter& in, const Args& args) {
    require_args(args, 2, "fix_modify ID keyword value ...");
    Fix* fix = in.sim().find_fix(args[0]);
    if (!fix) throw InputError("Could not find fix_modify ID '" + args[0] + "'");
    fix->modify(Args(args.begin() + 1, args.end()));
}
} // namespace
} // namespace granula

GRANULA_COMMAND("fix", granula::fix_command);
GRANULA_COMMAND("unfix", granula::unfix_command);
GRANULA_COMMAND("fix_modify", granula::fix_modify_command);
