#pragma once
// Deck commands. Every command, core ones included, is found by name in the command registry:
//   GRANULA_COMMAND("timestep", timestep_command);
// with a function void(Interpreter&, const Args&). The interpreter has done substitution and
// quote removal; args holds the words after the command name.
#include "core/Parse.h"
#include "core/Registry.h"

namespace granula {

class Interpreter;
using CommandFn = void (*)(Interpreter&, const Args&);
using CommandRegistry = Registry<CommandFn>;

} // namespace granula

#define GRANULA_COMMAND(name, fn)                                                                  \
    static const bool GRANULA_CONCAT(granula_command_registered_, __LINE__) =                      \
        ::granula::CommandRegistry::instance().add(name, fn, __FILE__)
