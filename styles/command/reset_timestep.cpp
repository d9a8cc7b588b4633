// reset_timestep N: the current step becomes N (LAMMPS's command). The simulated time goes on
// unchanged, as in LAMMPS, so `time` still counts from the start of the deck.
//
// Refused while something keeps a schedule in absolute steps that a jump would break: a dump
// (its next snapshot, its .pvd's steps) or a fix ave/time (its next sample step), as LAMMPS
// refuses time-dependent fixes. The study resets the step before its biaxial test, so that
// the test's steps, dumps and time series start at 0 and eps1 = EDOT dt step.
#include "api/Command.h"
#include "input/Interpreter.h"
#include "restart/Restart.h"
#include "run/Simulation.h"

#include <fmt/format.h>

namespace granula {
namespace {
void reset_timestep_command(Interpreter& in, const Args& args) {
    require_args(args, 1, "reset_timestep N");
    if (args.size() > 1)
        throw InputError("Illegal reset_timestep command: unexpected '" + args[1] +
                         "' (reset_timestep N)");
    const long long n = parse_int(args[0], "reset_timestep");
    if (n < 0) throw InputError("Timestep must be >= 0 in reset_timestep: '" + args[0] + "'");
    Simulation& sim = in.sim();
    if (!sim.dumps.empty())
        throw InputError("Cannot reset_timestep while dump '" + sim.dumps.front()->id() +
                         "' is defined (undump it first)");
    for (const auto& fix : sim.fixes)
        if (fix->style_name == "ave/time")
            throw InputError("Cannot reset_timestep while fix '" + fix->id() +
                             "' (ave/time) is defined: its schedule is in absolute steps");
    const long long shift = n - sim.step;
    // The step number is no change to the dynamics: a next run that would have reused the saved
    // forces (after a run or read_restart) still does, under the new number.
    const bool resumable =
        sim.resume_fingerprint && *sim.resume_fingerprint == restart::dynamics_fingerprint(sim);
    // A table of the current state keeps describing it under the new number; an older one
    // describes a step that no longer exists by its number.
    sim.contacts.step = sim.contacts.step == sim.step ? n : -1;
    sim.step = n;
    if (sim.neighbors.last_build_step >= 0) sim.neighbors.last_build_step += shift;
    sim.restart_schedule.last_step = -1;
    if (resumable) sim.resume_fingerprint = restart::dynamics_fingerprint(sim);
    ++sim.serial;
}
} // namespace
} // namespace granula

GRANULA_COMMAND("reset_timestep", granula::reset_timestep_command);
