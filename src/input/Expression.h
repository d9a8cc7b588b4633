#pragma once
// Equal-style formulas and the Boolean tests of the `if` command, with LAMMPS's grammar.
//
// Formulas (variable NAME equal ..., $(...), v_name in fixes):
//   numbers 1 1.5 .5 1e-3; PI; version; yes/no on/off true/false (1/0)
//   binary operators, loosest first, all left-associative (2^3^2 = 64, as in LAMMPS):
//     || |^   &&   == !=   < <= > >=   + -   * / %   ^
//   unary - and ! bind tightest (-2^2 = 4)
//   functions sqrt exp ln log abs sin cos tan asin acos atan atan2(y,x) ceil floor
//     round (floor(x+0.5)) random(lo,hi,seed) normal(mu,sigma,seed) stagger(x,y)
//     logfreq(x,y,z) stride(x,y,z) and, beyond LAMMPS 29Sep2021, ternary(test,a,b)
//   references v_name, c_ID, c_ID[i], f_ID, f_ID[i] and thermo keywords (step, time, ke...)
//
// Boolean tests (if "..." then ...): numbers and words (a letter, then letters, digits, '_' or
// '/'), parentheses, ! == != < <= > >= && || |^; words compare only with == and !=.
#include <cstdint>
#include <optional>
#include <string>

namespace granula {

class Variables;

/// What a formula needs from the simulation: c_/f_ references and thermo keywords. The
/// interpreter forwards to Simulation::reference() and Simulation::keyword().
class ExpressionContext {
public:
    virtual ~ExpressionContext() = default;
    /// c_ID (kind 'c') or f_ID (kind 'f'); index 0 is the scalar, i >= 1 the vector element.
    virtual double reference(char kind, const std::string& id, int index) = 0;
    /// A thermo keyword's value now, or nullopt when there is no such keyword.
    virtual std::optional<double> keyword(const std::string& name) = 0;
    /// The step stagger(), logfreq() and stride() work from (allowed before a box exists).
    virtual double current_step() { return keyword("step").value_or(0.0); }
    /// The run in progress, for ramp(), vdisplace(), swiggle() and cwiggle(): its first and last
    /// steps and the time step; nullopt between runs (LAMMPS refuses them there).
    struct RunWindow {
        double first_step, last_step, dt;
    };
    virtual std::optional<RunWindow> run_window() { return std::nullopt; }
};

/// Evaluates an equal-style formula. `context` may be null (then c_, f_ and thermo keywords are
/// errors). Throws InputError with LAMMPS's message and the offending text.
double evaluate_formula(const std::string& formula, Variables& variables,
                        ExpressionContext* context);

/// Evaluates the Boolean test of an `if` command (after $-substitution); nonzero is true.
double evaluate_boolean(const std::string& test);

/// Marsaglia's universal random number generator as LAMMPS's RanMars uses it (so that
/// random(lo,hi,seed) and normal() draw the same numbers as LAMMPS for the same seed).
class MarsagliaRandom {
public:
    explicit MarsagliaRandom(int seed);
    double uniform();
    double gaussian();

private:
    double u_[98] = {};
    int i97_ = 97, j97_ = 33;
    double c_ = 0, cd_ = 0, cm_ = 0;
    bool saved_ = false;
    double second_ = 0;
};

} // namespace granula
