#pragma once
// Reads decks line by line with LAMMPS's rules (Lexer.h), substitutes variables ($x, ${name},
// $(formula), $(formula:%fmt)) outside quotes, and runs each command through the command
// registry (api/Command.h): the language commands (variable, if, jump, ...) included.
//
// Errors: any exception a command throws leaves the interpreter as a LocatedError whose what()
// is "file:line: message" (the innermost deck and the first line of the command); main() prints
// it as "ERROR: file:line: message" and exits non-zero. `quit` throws QuitRequest.
#include "api/Evaluator.h"
#include "input/Expression.h"
#include "input/Lexer.h"
#include "input/Variables.h"

#include <istream>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace granula {

class Output;
class Simulation;

/// An error with the deck location it happened at; what() is "location: message".
class LocatedError : public std::runtime_error {
public:
    LocatedError(const std::string& location, const std::string& message)
        : std::runtime_error(location + ": " + message), location_(location), message_(message) {}
    const std::string& location() const { return location_; }
    const std::string& message() const { return message_; }

private:
    std::string location_, message_;
};

/// Thrown by `quit [status]`; main() returns the status. Not a std::exception on purpose, so
/// that no error handler turns it into an error.
struct QuitRequest {
    int status = 0;
};

class Interpreter : public Evaluator, private ExpressionContext {
public:
    explicit Interpreter(Output& output);
    ~Interpreter() override;
    Interpreter(const Interpreter&) = delete;
    Interpreter& operator=(const Interpreter&) = delete;

    Simulation& sim() { return *sim_; }
    Output& output() { return out_; }
    Variables& variables() { return variables_; }

    /// Runs a deck file (also `include`): throws InputError if it cannot be opened.
    void file(const std::string& path);
    /// Runs a deck from a stream (stdin: name "stdin"); jump SELF needs a seekable stream.
    void stream(std::istream& in, const std::string& name);
    /// Runs one command line (echoed, substituted, dispatched), as LAMMPS's Input::one().
    void one(const std::string& line);
    /// Recreates the Simulation (the `clear` command); variables survive, as in LAMMPS.
    void clear();
    /// "file:line" of the command being run ("-" when not reading a deck).
    std::string current_location() const;

    /// $-substitution of a line outside quotes; with `echo`, each step is echoed as LAMMPS does.
    std::string substitute(const std::string& text, bool echo);
    /// Echo settings (echo command, -echo flag).
    bool echo_screen = false, echo_log = true;

    // --- Evaluator: what the simulation asks while it runs ---------------------------------
    double variable_value(const std::string& name) override;
    bool has_variable(const std::string& name) const override;
    double evaluate(const std::string& expression) override;
    /// The context formulas use for c_/f_ references and thermo keywords (the Simulation).
    ExpressionContext* context() { return this; }

    // --- for the language commands (jump, label, next) --------------------------------------
    /// jump SELF/FILE [label]
    void jump(const std::string& target, const std::string* label);
    /// label NAME: ends a label search when it is the label being looked for.
    void label(const std::string& name);
    /// Set by `next` when a variable is exhausted: the next `jump` is skipped.
    bool jump_skip = false;
    /// Nesting of include files (bounded, so an include loop is an error, not a crash).
    int include_depth() const { return static_cast<int>(sources_.size()); }

private:
    struct Source;
    void run_source(Source& source);
    void execute(const std::string& line, bool echo_line);
    double reference(char kind, const std::string& id, int index) override;
    std::optional<double> keyword(const std::string& name) override;
    double current_step() override;
    std::optional<RunWindow> run_window() override;

    Output& out_;
    std::unique_ptr<Simulation> sim_;
    Variables variables_;
    std::vector<Source*> sources_; ///< decks being read, innermost last
    bool label_active_ = false;
    std::string label_;
};

} // namespace granula
