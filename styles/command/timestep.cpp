// timestep DT            the time step in seconds
// timestep F critical    F times sqrt(m_min / k_n), with the grains and pair coefficients now
#include "api/Command.h"
#include "input/Interpreter.h"
#include "run/Simulation.h"

#include <fmt/format.h>

namespace granula {
namespace {
void timestep_command(Interpreter& in, const Args& args) {
    require_args(args, 1, "timestep DT [critical]");
    Simulation& sim = in.sim();
    const double value = parse_double(args[0], "timestep");
    if (!(value > 0)) throw InputError("Illegal timestep '" + args[0] + "': must be positive");
    if (args.size() == 1) {
        sim.dt = value;
        return;
    }
    if (args[1] != "critical") unknown_keyword(args[1], "timestep", "critical");
    if (!sim.pair || sim.grains.count() == 0)
        throw InputError("timestep ... critical needs the grains and pair_coeff defined first");
    sim.pair->init();
    sim.dt = value * sim.critical_timestep();
    in.output().both(fmt::format("  timestep = {} sqrt(m_min/k_n) = {:.8g}\n", args[0], sim.dt));
}
} // namespace
} // namespace granula

GRANULA_COMMAND("timestep", granula::timestep_command);
