// dump ID GROUP STYLE N file [args]   |   undump ID   |   dump_modify ID keyword value ...
// The dump style receives "N file args..." and reads N itself (Dump::every).
#include "api/Command.h"
#include "input/Interpreter.h"
#include "run/Simulation.h"

namespace granula {
namespace {
void dump_command(Interpreter& in, const Args& args) {
    require_args(args, 5, "dump ID group-ID style N file [args]");
    Simulation& sim = in.sim();
    sim.groups.bit(args[1]);
    const auto& make = DumpRegistry::instance().get(args[2], "dump style");
    const long long every = parse_int(args[3], "dump N");
    if (every <= 0) throw InputError("Illegal dump N '" + args[3] + "': must be positive");
    auto dump = make(sim, args[0], args[1], Args(args.begin() + 3, args.end()));
    dump->every = static_cast<int>(every);
    sim.add_dump(std::move(dump));
}

void undump_command(Interpreter& in, const Args& args) {
    require_args(args, 1, "undump ID");
    in.sim().remove_dump(args[0]);
}

void dump_modify_command(Interpreter& in, const Args& args) {
    require_args(args, 2, "dump_modify ID keyword value ...");
    Dump* d = in.sim().find_dump(args[0]);
    if (!d) throw InputError("Could not find dump_modify ID '" + args[0] + "'");
    Args rest(args.begin() + 1, args.end());
    // Keywords every dump has; the rest go to the style.
    while (!rest.empty() && rest[0] == "every") {
        require_args(rest, 2, "dump_modify ID every N");
        const long long every = parse_int(rest[1], "dump_modify every");
        if (every <= 0) throw InputError("Illegal dump_modify every '" + rest[1] + "'");
        d->every = static_cast<int>(every);
        rest.erase(rest.begin(), rest.begin() + 2);
    }
    if (!rest.empty()) d->modify(rest);
}
} // namespace
} // namespace granula

GRANULA_COMMAND("dump", granula::dump_command);
GRANULA_COMMAND("undump", granula::undump_command);
GRANULA_COMMAND("dump_modify", granula::dump_modify_command);
