#pragma once
// Deck variables with LAMMPS's styles and redefinition rules (LAMMPS 29Sep2021):
//   variable NAME delete
//   variable NAME index v1 v2 ...        (-var NAME v1 v2 ... on the command line)
//   variable NAME loop N [pad] | loop N1 N2 [pad]
//   variable NAME world v | universe v1 v2 ... | uloop N [pad]   (one partition: index/loop)
//   variable NAME string text
//   variable NAME getenv ENVVAR
//   variable NAME format VAR "%.4f"
//   variable NAME equal "formula"
//   variable NAME internal 1.5
// Redefinition: index, loop, world, universe and uloop keep their first definition (so -var
// overrides a deck's default); string, getenv, format and equal are replaced, but only by the same
// style ("Cannot redefine variable as a different style"); internal keeps its value as LAMMPS
// 29Sep2021 does.
#include "input/Expression.h"

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace granula {

enum class VariableStyle {
    index,
    loop,
    world,
    universe,
    uloop,
    string,
    getenv,
    format,
    equal,
    internal
};

struct Variable {
    VariableStyle style = VariableStyle::index;
    std::vector<std::string> data; ///< index/world/universe values; string text; equal formula;
                                   ///< getenv name; format: {variable, format}
    std::size_t which = 0;         ///< current value of index/loop styles
    long long first = 1, last = 1; ///< loop range
    int pad = 0;                   ///< loop: zero-padded width (0: no padding)
    double value = 0.0;            ///< internal style
    std::size_t count() const;     ///< number of values of index/loop styles
};

class Variables {
public:
    /// The `variable` command (arguments after the word "variable").
    void command(const std::vector<std::string>& args);
    /// -var NAME v1 v2 ...: an index-style variable (kept if NAME exists, as LAMMPS).
    void set_index(const std::string& name, const std::vector<std::string>& values);
    /// Sets (or creates) an internal-style variable: for commands that publish a number.
    void set_internal(const std::string& name, double value);

    bool has(const std::string& name) const { return vars_.count(name) != 0; }
    const Variable* find(const std::string& name) const;
    void remove(const std::string& name) { vars_.erase(name); }
    std::vector<std::string> names() const;

    /// The text of a variable as $name / ${name} substitute it (equal: "%.15g"), nullopt when
    /// the variable does not exist or cannot give a string.
    std::optional<std::string> retrieve(const std::string& name, ExpressionContext* context);
    /// A variable as v_name inside a formula: internal by value, the others via retrieve() and
    /// atof() (so an equal-style value is rounded to 15 digits, as in LAMMPS).
    double formula_value(const std::string& name, ExpressionContext* context);
    /// Full-precision value for fixes (Evaluator::variable_value): equal-style evaluated now.
    double value(const std::string& name, ExpressionContext* context);
    /// True for styles that evaluate to a number (equal, internal).
    bool is_equal_style(const std::string& name) const;

    /// The `next` command; true when one of the variables was exhausted (and deleted).
    bool next(const std::vector<std::string>& names);

    /// Shared by random() and normal(): created on first use with that call's seed.
    MarsagliaRandom& random(int seed);

private:
    /// Guards against a variable defined through itself (infinite recursion).
    struct DepthGuard {
        explicit DepthGuard(Variables& v, const std::string& name);
        ~DepthGuard() { --vars.depth_; }
        Variables& vars;
    };
    std::map<std::string, Variable> vars_;
    std::unique_ptr<MarsagliaRandom> random_;
    int depth_ = 0;
};

/// "Variable name 'x' must have only alphanumeric characters or underscores" unless valid.
void check_variable_name(const std::string& name);

} // namespace granula
