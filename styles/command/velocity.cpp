// velocity G set VX VY [omega W]   |   velocity G zero linear|angular
#include "api/Command.h"
#include "input/Interpreter.h"
#include "run/Simulation.h"

namespace granula {
namespace {
void velocity_command(Interpreter& in, const Args& args) {
    require_args(args, 2, "velocity group-ID set|zero args");
    Simulation& sim = in.sim();
    Grains& g = sim.grains;
    const std::uint32_t bit = sim.groups.bit(args[0]);
    if (args[1] == "set") {
        require_args(args, 4, "velocity G set VX VY [omega W]");
        const bool keep_x = args[2] == "NULL", keep_y = args[3] == "NULL";
        const double vx = keep_x ? 0 : parse_double(args[2], "vx");
        const double vy = keep_y ? 0 : parse_double(args[3], "vy");
        double w = 0;
        bool set_w = false;
        for (std::size_t k = 4; k < args.size(); k += 2) {
            if (args[k] == "omega" && k + 1 < args.size()) {
                w = parse_double(args[k + 1], "omega");
                set_w = true;
            } else if (args[k] == "0" || args[k] == "NULL") { // a LAMMPS vz: ignored in 2D
                --k;
            } else {
                unknown_keyword(args[k], "velocity set", "omega");
            }
        }
        for (std::size_t i = 0; i < g.count(); ++i)
            if (g.mask[i] & bit) {
                if (!keep_x) g.v[i].x = vx;
                if (!keep_y) g.v[i].y = vy;
                if (set_w) g.omega[i] = w;
            }
    } else if (args[1] == "zero") {
        require_args(args, 3, "velocity G zero linear|angular");
        if (args[2] != "linear" && args[2] != "angular")
            throw InputError("Unknown velocity zero '" + args[2] + "'. Valid: linear angular");
        for (std::size_t i = 0; i < g.count(); ++i)
            if (g.mask[i] & bit) {
                if (args[2] == "linear")
                    g.v[i] = {};
                else
                    g.omega[i] = 0;
            }
    } else {
        throw InputError("Unknown velocity style '" + args[1] +
                         "'. Valid velocity styles are: set zero");
    }
}
} // namespace
} // namespace granula

GRANULA_COMMAND("velocity", granula::velocity_command);
