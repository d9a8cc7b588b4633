// units si: the only unit system (SI, per unit thickness in 2D). Accepted for LAMMPS familiarity.
#include "api/Command.h"

namespace granula {
namespace {
void units_command(Interpreter&, const Args& args) {
    require_args(args, 1, "units si");
    if (args[0] != "si")
        throw InputError("Unknown units style '" + args[0] + "'. Valid units styles are: si");
}
} // namespace
} // namespace granula

GRANULA_COMMAND("units", granula::units_command);
