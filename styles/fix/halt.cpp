// fix ID group halt N ATTRIBUTE OP VALUE [error hard|soft|continue] [message yes|no]
//
// LAMMPS's fix halt: every N steps (on steps that are multiples of N) the attribute is evaluated
// and compared with VALUE; when the condition holds the run ends after this step.
// ATTRIBUTE: v_name (an equal-style variable), or anything an equal-style formula accepts as a
// single word: c_ID, c_ID[i], f_ID, f_ID[i], a thermo keyword (ke, step, sxlo, lx, ...).
// OP: < <= > >= == != |^ (|^: exactly one of ATTRIBUTE and VALUE is nonzero).
// error hard: the run stops with an error (RunError); continue: the run ends and the deck goes
// on; soft (the default, as LAMMPS): the run ends; LAMMPS then also skips later runs, which
// Granula does not (yet) do: soft behaves as continue. message yes (default) prints the step and
// value. The group is ignored. Output: f_ID = the attribute's value at the last check.
// Each check also updates the fix's HaltReport, from which the run's progress line shows the
// distance to VALUE and the time left (< <= > >=), or only the steps and time (== != |^).
#include "core/Binary.h"
#include "run/Simulation.h"

#include <fmt/format.h>

namespace granula {

class HaltFix : public Fix {
public:
    enum class Op { lt, le, gt, ge, eq, ne, xor_ };
    enum class Mode { hard, soft, cont };

    HaltFix(Simulation& sim, const std::string& id, const std::string& group, const Args& args)
        : Fix(sim, id, group) {
        const char* usage =
            "fix ID group halt N attribute operator value [error hard|soft|continue] "
            "[message yes|no]";
        require_args(args, 4, usage);
        const long long n = parse_int(args[0], "fix halt N");
        if (n < 1) throw InputError("Illegal fix halt command: N = '" + args[0] + "' must be >= 1");
        nevery = static_cast<int>(n);
        attribute_ = args[1];
        const std::string& op = args[2];
        if (op == "<")
            op_ = Op::lt;
        else if (op == "<=")
            op_ = Op::le;
        else if (op == ">")
            op_ = Op::gt;
        else if (op == ">=")
            op_ = Op::ge;
        else if (op == "==")
            op_ = Op::eq;
        else if (op == "!=")
            op_ = Op::ne;
        else if (op == "|^")
            op_ = Op::xor_;
        else
            throw InputError("Invalid fix halt operator '" + op +
                             "'. Valid operators are: < <= > >= == != |^");
        value_ = parse_double(args[3], "fix halt value");
        report_.name = attribute_.rfind("v_", 0) == 0 ? attribute_.substr(2) : attribute_;
        report_.op = op;
        report_.target = value_;
        report_.ordered = op_ == Op::lt || op_ == Op::le || op_ == Op::gt || op_ == Op::ge;
        for (std::size_t k = 4; k < args.size(); k += 2) {
            if (k + 1 >= args.size()) throw InputError("Missing value after '" + args[k] + "'");
            const std::string& v = args[k + 1];
            if (args[k] == "error") {
                if (v == "hard")
                    mode_ = Mode::hard;
                else if (v == "soft")
                    mode_ = Mode::soft;
                else if (v == "continue")
                    mode_ = Mode::cont;
                else
                    throw InputError("Unknown fix halt error value '" + v +
                                     "'. Valid values are: hard soft continue");
            } else if (args[k] == "message") {
                message_ = parse_bool(v, "fix halt message");
            } else {
                unknown_keyword(args[k], "fix halt", "error message");
            }
        }
    }

    unsigned hooks() const override { return END_OF_STEP; }

    void init() override {
        if (!sim_.evaluator)
            throw InputError("fix halt needs the deck interpreter to evaluate '" + attribute_ +
                             "'");
        if (attribute_.rfind("v_", 0) == 0 && !sim_.evaluator->has_variable(attribute_.substr(2)))
            throw InputError("Could not find fix halt variable name '" + attribute_.substr(2) +
                             "'");
        report_.step = -1; // a new run: its first check gives the start value
    }

    // The condition is a variable or formula, which may read any compute.
    bool reads_output_on(long long step) const override { return step % nevery == 0; }

    void end_of_step() override {
        last_ = evaluate();
        if (report_.step < 0) report_.start = last_;
        report_.step = sim_.step;
        report_.value = last_;
        if (!holds(last_)) return;
        if (message_ || mode_ == Mode::hard)
            sim_.out.both(fmt::format("Fix halt condition for fix-id {} met on step {} with value "
                                      "{:.15g}\n",
                                      id_, sim_.step, last_));
        if (mode_ == Mode::hard)
            throw RunError(fmt::format("Fix halt condition for fix-id {} met on step {} ({} {} {})",
                                       id_, sim_.step, attribute_, op_name(), value_));
        request_halt(fmt::format("fix {} halt condition {} {} {} met with value {:.6g}", id_,
                                 attribute_, op_name(), value_, last_));
    }

    const HaltReport* halt_report() const override { return &report_; }

    std::optional<double> scalar() override { return last_; }

    void write_state(BinaryWriter& w) const override { w.value(last_); }
    void read_state(BinaryReader& r) override { r.value(last_); }

private:
    double evaluate() {
        if (attribute_.rfind("v_", 0) == 0)
            return sim_.evaluator->variable_value(attribute_.substr(2));
        return sim_.evaluator->evaluate(attribute_);
    }
    bool holds(double a) const {
        switch (op_) {
        case Op::lt:
            return a < value_;
        case Op::le:
            return a <= value_;
        case Op::gt:
            return a > value_;
        case Op::ge:
            return a >= value_;
        case Op::eq:
            return a == value_;
        case Op::ne:
            return a != value_;
        case Op::xor_:
            return (a != 0.0) != (value_ != 0.0);
        }
        return false;
    }
    const char* op_name() const {
        static const char* names[] = {"<", "<=", ">", ">=", "==", "!=", "|^"};
        return names[static_cast<int>(op_)];
    }

    std::string attribute_;
    Op op_ = Op::lt;
    double value_ = 0.0;
    Mode mode_ = Mode::soft;
    bool message_ = true;
    double last_ = 0.0;
    HaltReport report_;
};

} // namespace granula

GRANULA_FIX("halt", granula::HaltFix);
