// pair_style NAME [args]   |   pair_coeff * * keyword value ...
#include "api/Command.h"
#include "input/Interpreter.h"
#include "run/Simulation.h"

namespace granula {
namespace {
void pair_style_command(Interpreter& in, const Args& args) {
    require_args(args, 1, "pair_style NAME [args]");
    Simulation& sim = in.sim();
    const auto& make = PairRegistry::instance().get(args[0], "pair style");
    sim.pair = make(sim, Args(args.begin() + 1, args.end()));
    sim.pair_style = args[0];
}

void pair_coeff_command(Interpreter& in, const Args& args) {
    Simulation& sim = in.sim();
    if (!sim.pair) throw InputError("Pair_coeff command before pair_style is defined");
    sim.pair->coeff(args);
    sim.pair->coeff_lines.push_back(args); // replayed by read_restart
}
} // namespace
} // namespace granula

GRANULA_COMMAND("pair_style", granula::pair_style_command);
GRANULA_COMMAND("pair_coeff", granula::pair_coeff_command);
