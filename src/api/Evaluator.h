#pragma once
// What the simulation may ask of the interpreter while it runs: equal-style variables and
// expressions (fix halt conditions, servo targets given as v_name).
#include <string>

namespace granula {

class Evaluator {
public:
    virtual ~Evaluator() = default;
    /// Value of a variable as a number (equal-style evaluated now, others converted).
    virtual double variable_value(const std::string& name) = 0;
    virtual bool has_variable(const std::string& name) const = 0;
    /// Evaluates an equal-style expression now ("v_p >= 500", "c_sig[1]*2").
    virtual double evaluate(const std::string& expression) = 0;
};

} // namespace granula
