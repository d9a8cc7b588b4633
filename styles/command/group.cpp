// group ID id 1 2 5:10[:2] | id <op> N [M] | region R | shape NAME | subtract G1 G2 ...
//          | union G1 G2 ... | intersect G1 G2 ... | clear | delete
// Adds grains to a named group (LAMMPS semantics: the selection is added to what is there).
#include "api/Command.h"
#include "input/Interpreter.h"
#include "run/Simulation.h"

#include <fmt/format.h>

namespace granula {
namespace {

void add_ids(Grains& g, std::uint32_t bit, const Args& args) {
    const std::string& first = args[2];
    static const char* ops[] = {"<", "<=", ">", ">=", "==", "!=", "<>"};
    for (const char* op : ops)
        if (first == op) {
            require_args(args, 4, "group ID id <op> N [M]");
            const long long a = parse_int(args[3], "group id");
            const long long b = args.size() > 4 ? parse_int(args[4], "group id") : 0;
            const std::string o = op;
            if (o == "<>" && args.size() < 5) throw InputError("group id <> needs two values");
            for (std::size_t i = 0; i < g.count(); ++i) {
                const long long t = g.tag[i];
                const bool in = o == "<"    ? t < a
                                : o == "<=" ? t <= a
                                : o == ">"  ? t > a
                                : o == ">=" ? t >= a
                                : o == "==" ? t == a
                                : o == "!=" ? t != a
                                            : (t >= a && t <= b);
                if (in) g.mask[i] |= bit;
            }
            return;
        }
    for (std::size_t k = 2; k < args.size(); ++k) {
        const std::string& w = args[k];
        long long lo, hi, stride = 1;
        const auto c1 = w.find(':');
        if (c1 == std::string::npos) {
            lo = hi = parse_int(w, "group id");
        } else {
            lo = parse_int(w.substr(0, c1), "group id range");
            const auto c2 = w.find(':', c1 + 1);
            hi = parse_int(
                w.substr(c1 + 1, c2 == std::string::npos ? std::string::npos : c2 - c1 - 1),
                "group id range");
            if (c2 != std::string::npos) stride = parse_int(w.substr(c2 + 1), "group id stride");
            if (stride <= 0) throw InputError("Illegal group id range '" + w + "'");
        }
        for (std::size_t i = 0; i < g.count(); ++i) {
            const long long t = g.tag[i];
            if (t >= lo && t <= hi && (t - lo) % stride == 0) g.mask[i] |= bit;
        }
    }
}

void group_command(Interpreter& in, const Args& args) {
    require_args(args, 2, "group ID style args");
    Simulation& sim = in.sim();
    Grains& g = sim.grains;
    const std::string& name = args[0];
    const std::string& style = args[1];
    if (style == "delete") {
        const std::uint32_t bit = sim.groups.bit(name);
        for (auto& m : g.mask) m &= ~bit;
        sim.groups.remove(name);
        return;
    }
    if (name == "all" && style != "clear") throw InputError("Cannot change group 'all'");
    const std::uint32_t bit = sim.groups.find_or_create(name);
    if (style == "clear") {
        if (name == "all") throw InputError("Cannot clear group 'all'");
        for (auto& m : g.mask) m &= ~bit;
    } else if (style == "id") {
        require_args(args, 3, "group ID id list");
        add_ids(g, bit, args);
    } else if (style == "region") {
        require_args(args, 3, "group ID region R");
        auto it = sim.regions.find(args[2]);
        if (it == sim.regions.end())
            throw InputError("Group region '" + args[2] + "' does not exist");
        for (std::size_t i = 0; i < g.count(); ++i)
            if (it->second.contains(g.x[i])) g.mask[i] |= bit;
    } else if (style == "shape") {
        require_args(args, 3, "group ID shape NAME ...");
        for (std::size_t k = 2; k < args.size(); ++k) {
            const int s = sim.shapes.find(args[k]);
            if (s < 0) throw InputError("Group shape '" + args[k] + "' does not exist");
            for (std::size_t i = 0; i < g.count(); ++i)
                if (g.shape[i] == s) g.mask[i] |= bit;
        }
    } else if (style == "subtract" || style == "union" || style == "intersect") {
        require_args(args, 3, "group ID " + style + " G1 G2 ...");
        std::vector<std::uint32_t> bits;
        for (std::size_t k = 2; k < args.size(); ++k) bits.push_back(sim.groups.bit(args[k]));
        for (std::size_t i = 0; i < g.count(); ++i) {
            bool in_group;
            if (style == "union") {
                in_group = false;
                for (auto b : bits) in_group = in_group || (g.mask[i] & b);
            } else if (style == "intersect") {
                in_group = true;
                for (auto b : bits) in_group = in_group && (g.mask[i] & b);
            } else {
                in_group = g.mask[i] & bits[0];
                for (std::size_t b = 1; b < bits.size(); ++b)
                    in_group = in_group && !(g.mask[i] & bits[b]);
            }
            if (in_group) g.mask[i] |= bit;
        }
    } else {
        throw InputError("Unknown group style '" + style +
                         "'. Valid group styles are: id region shape subtract union intersect "
                         "clear delete");
    }
    std::size_t count = 0;
    for (auto m : g.mask) count += (m & bit) ? 1 : 0;
    in.output().both(fmt::format("{} grains in group {}\n", count, name));
}
} // namespace
} // namespace granula

GRANULA_COMMAND("group", granula::group_command);
