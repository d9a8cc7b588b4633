// The commands of the deck language itself, with LAMMPS 29Sep2021's syntax:
//   variable, next, label, jump, if, include, print, log, echo, clear, quit.
// Each registers itself in the command registry like any other command.
#include "api/Command.h"
#include "core/Error.h"
#include "core/Parse.h"
#include "input/Expression.h"
#include "input/Interpreter.h"
#include "output/AtomicFile.h"
#include "output/Output.h"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <memory>

namespace granula {

namespace {

void variable_command(Interpreter& in, const Args& args) {
    // LAMMPS substitutes the text of a string-style variable when it is defined, quoted or not
    // (lmp 2021: variable q string "q$x" keeps q5 after x changes); the other styles keep it.
    if (args.size() == 3 && args[1] == "string" && args[2].find('$') != std::string::npos) {
        Args substituted = args;
        substituted[2] = in.substitute(args[2], true);
        in.variables().command(substituted);
        return;
    }
    in.variables().command(args);
}

void next_command(Interpreter& in, const Args& args) {
    if (in.variables().next(args)) in.jump_skip = true;
}

void label_command(Interpreter& in, const Args& args) {
    if (args.size() != 1) throw InputError("Illegal label command: usage is label NAME");
    in.label(args[0]);
}

void jump_command(Interpreter& in, const Args& args) {
    if (args.empty() || args.size() > 2)
        throw InputError("Illegal jump command: usage is jump SELF|FILE [label]");
    in.jump(args[0], args.size() == 2 ? &args[1] : nullptr);
}

void include_command(Interpreter& in, const Args& args) {
    if (args.size() != 1) throw InputError("Illegal include command: usage is include FILE");
    in.file(args[0]);
}

/// The commands of one branch of an if: args[first..last), each one quoted command line.
void run_branch(Interpreter& in, const Args& args, std::size_t first, std::size_t last) {
    if (last <= first) throw InputError("Illegal if command: a branch has no command");
    // copies: running a command may not touch args, but keep them independent anyway
    const std::vector<std::string> commands(args.begin() + static_cast<std::ptrdiff_t>(first),
                                            args.begin() + static_cast<std::ptrdiff_t>(last));
    for (const std::string& c : commands)
        if (c.empty()) throw InputError("Illegal if command: empty command \"\"");
    for (const std::string& c : commands) in.one(c);
}

void if_command(Interpreter& in, const Args& args) {
    if (args.size() < 3)
        throw InputError("Illegal if command: usage is if TEST then COMMANDS [elif TEST "
                         "COMMANDS] [else COMMANDS]");
    if (args[1] != "then")
        throw InputError("Illegal if command: expected 'then' after the test, got '" + args[1] +
                         "'");
    const std::size_t narg = args.size();
    auto branch_end = [&](std::size_t k) {
        while (k < narg && args[k] != "elif" && args[k] != "else") ++k;
        return k;
    };
    double test = evaluate_boolean(in.substitute(args[0], false));
    std::size_t first = 2;
    std::size_t end = branch_end(first);
    if (test != 0.0) {
        run_branch(in, args, first, end);
        return;
    }
    std::size_t k = end;
    while (k < narg) {
        if (k + 2 > narg)
            throw InputError("Illegal if command: '" + args[k] + "' needs " +
                             (args[k] == "elif" ? "a test and commands" : "commands"));
        if (args[k] == "elif") {
            test = evaluate_boolean(in.substitute(args[k + 1], false));
            first = k + 2;
        } else {
            test = 1.0;
            first = k + 1;
        }
        end = branch_end(first);
        if (test != 0.0) {
            run_branch(in, args, first, end);
            return;
        }
        k = end;
    }
}

void print_command(Interpreter& in, const Args& args) {
    if (args.empty())
        throw InputError("Illegal print command: usage is print TEXT [file F] [append F] "
                         "[screen yes/no] [universe yes/no]");
    const std::string text = in.substitute(args[0], false);
    std::unique_ptr<std::ofstream> file;
    std::string file_name;
    bool screen = true, universe = false;
    for (std::size_t k = 1; k < args.size(); k += 2) {
        const std::string& key = args[k];
        if (key != "file" && key != "append" && key != "screen" && key != "universe")
            throw InputError("Illegal print command: unknown keyword '" + key +
                             "' (valid: file append screen universe; quote text with spaces)");
        if (k + 1 >= args.size())
            throw InputError("Illegal print command: keyword '" + key + "' needs a value");
        const std::string& value = args[k + 1];
        if (key == "file" || key == "append") {
            if (const std::string error = make_parent_directories(value); !error.empty())
                throw InputError("Cannot open print file '" + value + "': " + error);
            file = std::make_unique<std::ofstream>(value,
                                                   key == "file" ? std::ios::trunc : std::ios::app);
            if (!*file)
                throw InputError("Cannot open print file '" + value + "': " + std::strerror(errno));
            file_name = value;
        } else if (key == "screen") {
            screen = parse_bool(value, "print screen");
        } else {
            universe = parse_bool(value, "print universe");
        }
    }
    Output& out = in.output();
    if (screen) out.both(text + "\n");
    if (file) {
        errno = 0;
        *file << text << '\n';
        file->close(); // the text reaches the file here: a full disk shows now, not never
        if (file->fail())
            throw RunError("Cannot write print file '" + file_name +
                           "': " + (errno != 0 ? std::strerror(errno) : "input/output error"));
    }
    // one partition: the universe screen and log are the screen and log (LAMMPS prints twice)
    if (universe) out.both(text + "\n");
}

void log_command(Interpreter& in, const Args& args) {
    if (args.empty() || args.size() > 2)
        throw InputError("Illegal log command: usage is log FILE|none [append]");
    bool append = false;
    if (args.size() == 2) {
        if (args[1] != "append")
            throw InputError("Illegal log command: expected 'append', got '" + args[1] + "'");
        append = true;
    }
    in.output().set_log(args[0], append);
}

void echo_command(Interpreter& in, const Args& args) {
    if (args.size() != 1)
        throw InputError("Illegal echo command: usage is echo none|screen|log|both");
    const std::string& a = args[0];
    if (a == "none")
        in.echo_screen = in.echo_log = false;
    else if (a == "screen") {
        in.echo_screen = true;
        in.echo_log = false;
    } else if (a == "log") {
        in.echo_screen = false;
        in.echo_log = true;
    } else if (a == "both")
        in.echo_screen = in.echo_log = true;
    else
        unknown_keyword(a, "echo command", "none screen log both");
}

void clear_command(Interpreter& in, const Args& args) {
    if (!args.empty()) throw InputError("Illegal clear command: it takes no arguments");
    in.clear();
}

void quit_command(Interpreter&, const Args& args) {
    if (args.size() > 1) throw InputError("Illegal quit command: usage is quit [status]");
    QuitRequest q;
    if (!args.empty()) {
        const long long status = parse_int(args[0], "quit status");
        q.status = static_cast<int>(status & 0xff);
    }
    throw q;
}

} // namespace

GRANULA_COMMAND("variable", variable_command);
GRANULA_COMMAND("next", next_command);
GRANULA_COMMAND("label", label_command);
GRANULA_COMMAND("jump", jump_command);
GRANULA_COMMAND("include", include_command);
GRANULA_COMMAND("if", if_command);
GRANULA_COMMAND("print", print_command);
GRANULA_COMMAND("log", log_command);
GRANULA_COMMAND("echo", echo_command);
GRANULA_COMMAND("clear", clear_command);
GRANULA_COMMAND("quit", quit_command);

/// Referenced by the Interpreter so that the linker keeps this file (and its registrations)
/// when granula_core is linked as a static library.
void link_language_commands() {}

} // namespace granula
