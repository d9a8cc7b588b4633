// dimension 2: Granula is two-dimensional only; the command exists so LAMMPS-style decks read.
#include "api/Command.h"

namespace granula {
namespace {
void dimension_command(Interpreter&, const Args& args) {
    require_args(args, 1, "dimension 2");
    if (args[0] != "2")
        throw InputError("Illegal dimension '" + args[0] +
                         "': Granula is two-dimensional (dimension 2)");
}
} // namespace
} // namespace granula

GRANULA_COMMAND("dimension", granula::dimension_command);
