#pragma once
// Deck lines run through the interpreter in this process, screen off: for tests that drive a
// simulation by commands and then look at its state or at the error a line gives.
#include "input/Interpreter.h"
#include "output/Output.h"
#include "run/Simulation.h"

#include <exception>
#include <memory>
#include <sstream>
#include <string>

namespace granula::test {

struct Deck {
    Output out;
    std::unique_ptr<Interpreter> in;
    Deck() {
        out.set_screen("none");
        in = std::make_unique<Interpreter>(out);
    }
    /// Runs each non-empty line of `lines` in turn.
    void run(const std::string& lines) {
        std::istringstream text(lines);
        for (std::string line; std::getline(text, line);)
            if (!line.empty()) in->one(line);
    }
    Simulation& sim() { return in->sim(); }
    /// The error message of lines that must fail ("no error" when they did not).
    std::string error(const std::string& lines) {
        try {
            run(lines);
        } catch (const std::exception& e) {
            return e.what();
        }
        return "no error";
    }
};

} // namespace granula::test
