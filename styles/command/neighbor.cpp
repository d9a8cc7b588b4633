// neighbor SKIN [bin]   |   neigh_modify every N delay N check yes|no
// The skin is in metres; the list covers bounding circles + skin and is rebuilt when a grain
// moved (or grew) by more than half the skin since the last build.
#include "api/Command.h"
#include "input/Interpreter.h"
#include "run/Simulation.h"

namespace granula {
namespace {
void neighbor_command(Interpreter& in, const Args& args) {
    require_args(args, 1, "neighbor SKIN [bin]");
    const double skin = parse_double(args[0], "neighbor skin");
    if (skin < 0) throw InputError("Illegal neighbor skin '" + args[0] + "': must be >= 0");
    if (args.size() > 1 && args[1] != "bin")
        throw InputError("Unknown neighbor style '" + args[1] +
                         "'. Valid neighbor styles are: bin");
    in.sim().neighbors.settings.skin = skin;
    in.sim().neighbors.invalidate();
}

void neigh_modify_command(Interpreter& in, const Args& args) {
    require_args(args, 2, "neigh_modify every N delay N check yes|no");
    NeighborSettings& s = in.sim().neighbors.settings;
    for (std::size_t k = 0; k < args.size(); k += 2) {
        if (k + 1 >= args.size()) throw InputError("Missing value after '" + args[k] + "'");
        if (args[k] == "every")
            s.every = static_cast<int>(parse_int(args[k + 1], "every"));
        else if (args[k] == "delay")
            s.delay = static_cast<int>(parse_int(args[k + 1], "delay"));
        else if (args[k] == "check")
            s.check = parse_bool(args[k + 1], "check");
        else
            unknown_keyword(args[k], "neigh_modify", "every delay check");
    }
    if (s.every < 1) throw InputError("Illegal neigh_modify every: must be >= 1");
    if (s.delay < 0) throw InputError("Illegal neigh_modify delay: must be >= 0");
}
} // namespace
} // namespace granula

GRANULA_COMMAND("neighbor", granula::neighbor_command);
GRANULA_COMMAND("neigh_modify", granula::neigh_modify_command);
