#include "input/Interpreter.h"

#include "api/Command.h"
#include "core/Error.h"
#include "input/Format.h"
#include "output/Output.h"
#include "restart/Signals.h"
#include "run/Simulation.h"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>

namespace granula {

// Defined in LanguageCommands.cpp and ThermoCommands.cpp: calling them keeps those files (and
// their command registrations) in every program that links granula_core.
void link_language_commands();
void link_thermo_commands();

namespace {
constexpr std::size_t max_line_length = 64u
                                        << 20; ///< a substituted line longer than this is an error
constexpr std::size_t max_include_depth = 64;
} // namespace

/// A deck being read: its name (for error locations), the stream, the line reader.
struct Interpreter::Source {
    std::string name;
    std::unique_ptr<std::istream> owned;
    std::istream* in = nullptr;
    LineReader reader;
    long line = 0; ///< first line of the command being run
    bool is_stdin = false;

    Source(std::string n, std::istream& s) : name(std::move(n)), in(&s), reader(s) {}
};

Interpreter::Interpreter(Output& output) : out_(output) {
    link_language_commands();
    link_thermo_commands();
    clear();
}

Interpreter::~Interpreter() = default;

void Interpreter::clear() {
    sim_.reset(); // the old scene goes first: its styles may hold resources (files)
    sim_ = std::make_unique<Simulation>(out_);
    sim_->evaluator = this;
}

std::string Interpreter::current_location() const {
    if (sources_.empty()) return "-";
    const Source& s = *sources_.back();
    return s.name + ":" + std::to_string(s.line);
}

namespace {
std::unique_ptr<std::istream> open_deck(const std::string& path) {
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec))
        throw InputError("Cannot open input script '" + path + "': it is a directory");
    auto f = std::make_unique<std::ifstream>(path, std::ios::binary);
    if (!*f) throw InputError("Cannot open input script '" + path + "': " + std::strerror(errno));
    return f;
}
} // namespace

void Interpreter::file(const std::string& path) {
    if (sources_.size() >= max_include_depth)
        throw InputError("Input files nested more than 64 deep at '" + path +
                         "' (an include loop?)");
    std::unique_ptr<std::istream> f = open_deck(path);
    Source source(path, *f);
    source.owned = std::move(f);
    run_source(source);
}

void Interpreter::stream(std::istream& in, const std::string& name) {
    Source source(name, in);
    source.is_stdin = (&in == &std::cin) || name == "stdin" || name == "-";
    run_source(source);
}

void Interpreter::run_source(Source& source) {
    sources_.push_back(&source);
    struct Pop {
        std::vector<Source*>& v;
        ~Pop() { v.pop_back(); }
    } pop{sources_};

    for (;;) {
        std::optional<LogicalLine> line = source.reader.next();
        if (!line) break;
        source.line = line->first_line;
        try {
            // A deck that loops without a run (label/jump) sees SIGINT and SIGTERM here, before
            // its next command, and stops as a run does.
            if (const int signal = signals::pending_stop()) sim_->stop_on_signal(signal, false);
            execute(line->text, true);
            // a log or screen that cannot be written fails at the line that wrote to it
            out_.flush();
        } catch (const LocatedError&) {
            throw;
        } catch (const QuitRequest&) {
            throw;
        } catch (const std::exception& e) {
            throw LocatedError(current_location(), e.what());
        } catch (...) {
            throw LocatedError(current_location(), "Unknown error");
        }
    }
    if (label_active_) {
        source.line = source.reader.line();
        throw LocatedError(current_location(),
                           "Label wasn't found in input script: no 'label " + label_ + "'");
    }
}

void Interpreter::one(const std::string& line) {
    execute(line, true);
}

void Interpreter::execute(const std::string& line, bool echo_line) {
    if (echo_line && !label_active_) {
        if (echo_screen) out_.screen(line + "\n");
        if (echo_log) out_.log(line + "\n");
    }
    std::string text = strip_comment(line);
    if (!label_active_) text = substitute(text, true);
    std::vector<std::string> words = split_words(text);
    if (words.empty()) return;
    if (label_active_ && words[0] != "label") return;
    const auto& registry = CommandRegistry::instance();
    if (!registry.has(words[0]))
        throw InputError("Unknown command '" + words[0] +
                         "'. Valid commands are: " + registry.joined_names());
    CommandFn fn = registry.get(words[0], "command");
    Args args(words.begin() + 1, words.end());
    fn(*this, args);
}

std::string Interpreter::substitute(const std::string& text, bool echo) {
    // As LAMMPS 29Sep2021's Input::substitute(): the value replaces the reference and the scan
    // goes on after it, so a value holding "$y" or a quote is copied as it is (lmp 2021 prints
    // "c=$x" for: variable c index "$x" / print "c=$c").
    std::string str = text;
    QuoteTracker quotes;
    std::size_t i = 0;
    while (i < str.size()) {
        const std::size_t n = str.size();
        if (str[i] == '$' && !quotes.inside()) {
            std::string name;
            std::optional<std::string> value;
            std::size_t beyond = 0;
            if (i + 1 < n && str[i + 1] == '{') {
                const std::size_t close = str.find('}', i + 2);
                if (close == std::string::npos)
                    throw InputError("Invalid variable name: no closing '}' in '" + str.substr(i) +
                                     "'");
                name = str.substr(i + 2, close - i - 2);
                beyond = close + 1;
                value = variables_.retrieve(name, this);
            } else if (i + 1 < n && str[i + 1] == '(') {
                std::size_t k = i + 2;
                int depth = 0;
                while (k < n && (str[k] != ')' || depth != 0)) {
                    if (str[k] == '(')
                        ++depth;
                    else if (str[k] == ')')
                        --depth;
                    ++k;
                }
                if (k >= n)
                    throw InputError("Invalid immediate variable: no closing ')' in '" +
                                     str.substr(i) + "'");
                std::string formula = str.substr(i + 2, k - i - 2);
                beyond = k + 1;
                std::string fmt = "%.20g";
                const std::size_t colon = formula.rfind(':');
                if (colon != std::string::npos && colon + 1 < formula.size() &&
                    formula[colon + 1] == '%') {
                    fmt = formula.substr(colon + 1);
                    formula.resize(colon);
                    if (!lammps_float_format_ok(fmt))
                        throw InputError("Incorrect conversion in format string '" + fmt +
                                         "' of $(" + formula +
                                         ":...): expected %[width].<precision> then f, g or e");
                }
                name = "(" + formula + ")";
                value = format_user(fmt, evaluate_formula(formula, variables_, this));
            } else {
                name = i + 1 < n ? std::string(1, str[i + 1]) : std::string();
                beyond = std::min(i + 2, n);
                value = variables_.retrieve(name, this);
            }
            if (!value)
                throw InputError("Substitution for illegal variable '" + name + "'" +
                                 (variables_.has(name) ? "" : ": no such variable"));
            if (i + value->size() + (n - beyond) > max_line_length)
                throw InputError("Input line longer than 64 MB after variable substitution");
            str.replace(i, beyond - i, *value);
            if (echo && !label_active_) {
                if (echo_screen) out_.screen(str + "\n");
                if (echo_log) out_.log(str + "\n");
            }
            i += value->size();
            continue;
        }
        i += quotes.step(str, i);
    }
    return str;
}

void Interpreter::jump(const std::string& target, const std::string* label) {
    if (jump_skip) {
        jump_skip = false;
        return;
    }
    if (sources_.empty()) throw InputError("Cannot jump: no input deck is being read");
    Source& s = *sources_.back();
    if (target == "SELF") {
        if (s.is_stdin || !s.reader.rewind())
            throw InputError("Cannot jump SELF in '" + s.name +
                             "': standard input cannot be read again (use -in FILE)");
    } else {
        std::unique_ptr<std::istream> f = open_deck(target);
        s.owned = std::move(f);
        s.in = s.owned.get();
        s.reader.reset(*s.in);
        s.name = target;
        s.is_stdin = false;
    }
    if (label) {
        label_active_ = true;
        label_ = *label;
    }
}

void Interpreter::label(const std::string& name) {
    if (label_active_ && label_ == name) label_active_ = false;
}

double Interpreter::variable_value(const std::string& name) {
    return variables_.value(name, this);
}

bool Interpreter::has_variable(const std::string& name) const {
    return variables_.has(name);
}

double Interpreter::evaluate(const std::string& expression) {
    return evaluate_formula(expression, variables_, this);
}

double Interpreter::reference(char kind, const std::string& id, int index) {
    return sim_->reference(kind, id, index);
}

std::optional<double> Interpreter::keyword(const std::string& name) {
    // lmp 2021: print $(step) before create_box is "Variable evaluation before simulation box is
    // defined"; a known keyword is refused the same way here, an unknown one stays unknown.
    std::optional<double> value = sim_->keyword(name);
    if (value && !sim_->box.defined)
        throw InputError("Variable evaluation before simulation box is defined: thermo keyword '" +
                         name + "' needs create_box (or read_restart) first");
    return value;
}

double Interpreter::current_step() {
    return static_cast<double>(sim_->step);
}

std::optional<ExpressionContext::RunWindow> Interpreter::run_window() {
    if (!sim_->running) return std::nullopt;
    return RunWindow{static_cast<double>(sim_->run_first), static_cast<double>(sim_->run_last),
                     sim_->dt};
}

} // namespace granula
