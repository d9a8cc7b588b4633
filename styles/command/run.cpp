// run N [upto] [pre yes|no] [post yes|no]
#include "api/Command.h"
#include "input/Interpreter.h"
#include "run/Simulation.h"

namespace granula {
namespace {
void run_command(Interpreter& in, const Args& args) {
    require_args(args, 1, "run N [upto] [pre yes|no] [post yes|no]");
    Simulation& sim = in.sim();
    long long n = parse_int(args[0], "run");
    bool upto = false, pre = true, post = true;
    for (std::size_t k = 1; k < args.size(); ++k) {
        if (args[k] == "upto")
            upto = true;
        else if (args[k] == "pre" && k + 1 < args.size())
            pre = parse_bool(args[++k], "run pre");
        else if (args[k] == "post" && k + 1 < args.size())
            post = parse_bool(args[++k], "run post");
        else
            unknown_keyword(args[k], "run", "upto pre post");
    }
    if (upto) n -= sim.step;
    if (n < 0)
        throw InputError("Invalid run command: N = " + args[0] + " is before the current step");
    sim.run(n, pre, post);
}
} // namespace
} // namespace granula

GRANULA_COMMAND("run", granula::run_command);
