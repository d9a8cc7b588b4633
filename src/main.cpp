// granula: the command-line driver, with LAMMPS's flags.
//   granula [-in FILE] [-var NAME VALUE ...] [-log FILE|none] [-echo none|screen|log|both]
//           [-screen none|FILE] [-help]
// Reads the deck from standard input without -in. Prints "Granula (version)" first and
// "Total wall time: H:MM:SS" last; an error is one line "ERROR: file:line: message" and a
// non-zero exit status. This is the only place that exits.
#include "api/Command.h"
#include "api/Style.h"
#include "core/Error.h"
#include "input/Interpreter.h"
#include "input/Lexer.h"
#include "output/Output.h"
#include "restart/Signals.h"

#include <chrono>
#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

#ifndef GRANULA_VERSION
#define GRANULA_VERSION "dev"
#endif

namespace {

using namespace granula;

struct Options {
    std::string in; ///< empty: stdin
    std::string log = "log.granula";
    std::string screen; ///< empty: stdout
    std::string echo;   ///< empty: the default (log)
    std::vector<std::pair<std::string, std::vector<std::string>>> vars;
    bool help = false;
};

/// A command-line problem: reported as "ERROR: command line: ...".
struct UsageError {
    std::string message;
};

bool flag_is(const std::string& a, const char* full, const char* abbrev) {
    return a == full || a == abbrev;
}

Options parse_options(int argc, char** argv) {
    Options o;
    std::vector<std::string> a(argv + 1, argv + argc);
    for (std::size_t i = 0; i < a.size();) {
        const std::string& f = a[i];
        auto value = [&]() -> const std::string& {
            if (i + 1 >= a.size())
                throw UsageError{"Invalid command-line argument: '" + f + "' needs a value"};
            return a[i + 1];
        };
        if (flag_is(f, "-in", "-i")) {
            o.in = value();
            i += 2;
        } else if (flag_is(f, "-log", "-l")) {
            o.log = value();
            i += 2;
        } else if (flag_is(f, "-screen", "-sc")) {
            o.screen = value();
            i += 2;
        } else if (flag_is(f, "-echo", "-e")) {
            o.echo = value();
            if (o.echo != "none" && o.echo != "screen" && o.echo != "log" && o.echo != "both")
                throw UsageError{"Invalid command-line argument: -echo '" + o.echo +
                                 "'. Valid choices are: none screen log both"};
            i += 2;
        } else if (flag_is(f, "-var", "-v")) {
            if (i + 2 >= a.size())
                throw UsageError{"Invalid command-line argument: -var needs a name and at least "
                                 "one value"};
            std::vector<std::string> values;
            std::size_t j = i + 2;
            values.push_back(a[j++]);
            // as LAMMPS: values run up to the next argument starting with '-'
            while (j < a.size() && !a[j].empty() && a[j][0] != '-') values.push_back(a[j++]);
            for (const auto& [name, v] : o.vars)
                if (name == a[i + 1])
                    throw UsageError{"Invalid command-line argument: variable '" + name +
                                     "' given twice with -var"};
            o.vars.emplace_back(a[i + 1], std::move(values));
            i = j;
        } else if (flag_is(f, "-help", "-h")) {
            o.help = true;
            i += 1;
        } else if (flag_is(f, "-nocite", "-nc")) {
            i += 1; // accepted for LAMMPS users' scripts: Granula prints no citation reminder
        } else {
            throw UsageError{"Invalid command-line argument '" + f +
                             "'. Valid arguments are: -echo -help -in -log -screen -var (and "
                             "-e -h -i -l -sc -v)"};
        }
    }
    return o;
}

/// Names in columns of 16 characters, 80 per line, as `lmp -h` prints them.
void print_columns(std::ostream& os, const std::vector<std::string>& names) {
    if (names.empty()) {
        os << "(none)\n";
        return;
    }
    std::size_t pos = 0;
    for (const std::string& name : names) {
        std::size_t width = 16;
        while (width <= name.size()) width += 16;
        if (pos > 0 && pos + width > 80) {
            os << '\n';
            pos = 0;
        }
        os << name << std::string(width - name.size(), ' ');
        pos += width;
    }
    os << '\n';
}

void print_help(std::ostream& os) {
    os << "\nGranula " << GRANULA_VERSION
       << " - a 2D discrete element simulator for granular media\n\n"
       << "Usage example: granula -var seed 1 -echo screen -in in.deck\n\n"
       << "List of command line options supported by this Granula executable:\n\n"
       << "-echo none/screen/log/both  : echoing of input script (-e)\n"
       << "-help                       : print this help message (-h)\n"
       << "-in none/filename           : read input from file or stdin (default) (-i)\n"
       << "-log none/filename          : where to send log output (-l)\n"
       << "-screen none/filename       : where to send screen output (-sc)\n"
       << "-var varname value          : set index style variable (-v)\n\n"
       << "List of individual style options included in this Granula executable\n\n";
    os << "* Pair styles:\n\n";
    print_columns(os, PairRegistry::instance().names());
    os << "\n* Fix styles\n\n";
    print_columns(os, FixRegistry::instance().names());
    os << "\n* Compute styles:\n\n";
    print_columns(os, ComputeRegistry::instance().names());
    os << "\n* Dump styles:\n\n";
    print_columns(os, DumpRegistry::instance().names());
    os << "\n* Command styles\n\n";
    print_columns(os, CommandRegistry::instance().names());
    os << '\n';
}

std::string wall_time(double seconds) {
    const long long s = static_cast<long long>(seconds);
    char buf[64];
    std::snprintf(buf, sizeof buf, "%lld:%02lld:%02lld", s / 3600, (s / 60) % 60, s % 60);
    return buf;
}

} // namespace

int main(int argc, char** argv) {
    const auto start = std::chrono::steady_clock::now();
    Options options;
    try {
        options = parse_options(argc, argv);
    } catch (const UsageError& e) {
        std::cout << "ERROR: command line: " << printable(e.message) << std::endl;
        return 1;
    }
    if (options.help) {
        print_help(std::cout);
        return 0;
    }

    Output out;
    bool screen_is_stdout = true;
    auto report = [&](const std::string& text) {
        const std::string line = "ERROR: " + printable(text) + "\n";
        try {
            out.both(line);
            out.flush();
        } catch (const std::exception&) { // a stream failing now: standard error still tells
        }
        if (!screen_is_stdout || out.screen_lost()) std::cerr << line << std::flush;
    };
    try {
        if (!options.screen.empty()) {
            out.set_screen(options.screen);
            screen_is_stdout = false;
        }
        if (options.log != "none") out.set_log(options.log);
    } catch (const std::exception& e) {
        report(std::string("command line: ") + e.what());
        return 1;
    }

    int status = 0;
    try {
        out.both(std::string("Granula (") + GRANULA_VERSION + ")\n");
        Interpreter interp(out);
        signals::install_stop_handlers(); // SIGINT/SIGTERM: restart file, then exit 1
        if (!options.echo.empty()) {
            interp.echo_screen = options.echo == "screen" || options.echo == "both";
            interp.echo_log = options.echo == "log" || options.echo == "both";
        }
        try {
            for (const auto& [name, values] : options.vars)
                interp.variables().set_index(name, values);
        } catch (const std::exception& e) {
            throw LocatedError("command line", e.what());
        }
        if (options.in.empty())
            interp.stream(std::cin, "stdin");
        else if (options.in != "none")
            interp.file(options.in);
        const double seconds =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        out.both("Total wall time: " + wall_time(seconds) + "\n");
        out.flush(); // the last text lost is an error too
    } catch (const QuitRequest& q) {
        status = q.status;
    } catch (const LocatedError& e) {
        report(e.what());
        status = 1;
    } catch (const std::exception& e) {
        // an error outside any deck line (opening the -in file, ...)
        report((options.in.empty() ? std::string("stdin") : options.in) + ": " + e.what());
        status = 1;
    } catch (...) {
        report("unknown error");
        status = 1;
    }
    try {
        out.flush();
    } catch (const std::exception& e) { // after quit: the log may still fail
        report(e.what());
        if (status == 0) status = 1;
    }
    return status;
}
