// thermo, thermo_style, thermo_modify: the deck side of output/Thermo.h.
#include "api/Command.h"
#include "core/Error.h"
#include "core/Parse.h"
#include "input/Interpreter.h"
#include "run/Simulation.h"

namespace granula {

namespace {

void thermo_command(Interpreter& in, const Args& args) {
    if (args.size() != 1) throw InputError("Illegal thermo command: usage is thermo N");
    const long long n = parse_int(args[0], "thermo output interval");
    if (n < 0 || n > 2147483647LL)
        throw InputError("Illegal thermo command: the interval must be >= 0, got '" + args[0] +
                         "'");
    in.sim().thermo.every = static_cast<int>(n);
}

void thermo_style_command(Interpreter& in, const Args& args) {
    // c_ID[*] / f_ID[*]: one column per element, as LAMMPS expands them
    Args expanded;
    for (std::size_t k = 0; k < args.size(); ++k) {
        const std::string& a = args[k];
        if (k > 0 && a.size() > 5 && (a[0] == 'c' || a[0] == 'f') && a[1] == '_' &&
            a.compare(a.size() - 3, 3, "[*]") == 0) {
            const std::string id = a.substr(2, a.size() - 5);
            std::size_t n = 0;
            if (a[0] == 'c') {
                Compute* c = in.sim().find_compute(id);
                if (!c) throw InputError("Could not find thermo_style compute ID '" + id + "'");
                n = c->vector_size();
            } else {
                Fix* f = in.sim().find_fix(id);
                if (!f) throw InputError("Could not find thermo_style fix ID '" + id + "'");
                n = f->vector_size();
            }
            if (n == 0)
                throw InputError("Thermo keyword '" + a + "': " + id + " has no vector to expand");
            for (std::size_t i = 1; i <= n; ++i)
                expanded.push_back(a.substr(0, a.size() - 2) + std::to_string(i) + "]");
        } else {
            expanded.push_back(a);
        }
    }
    in.sim().thermo.set_style(expanded);
}

void thermo_modify_command(Interpreter& in, const Args& args) {
    in.sim().thermo.modify(args);
}

} // namespace

GRANULA_COMMAND("thermo", thermo_command);
GRANULA_COMMAND("thermo_style", thermo_style_command);
GRANULA_COMMAND("thermo_modify", thermo_modify_command);

/// Referenced by the Interpreter so that the linker keeps this file's registrations.
void link_thermo_commands() {}

} // namespace granula
