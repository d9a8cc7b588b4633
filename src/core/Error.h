#pragma once
// Errors that reach the user. Only main() turns them into an exit code; the interpreter adds
// the file and line. The message quotes the offending word and, where it helps, the valid choices.
#include <stdexcept>
#include <string>

namespace granula {

/// Bad input: an unknown command or style, a wrong argument, a missing file.
class InputError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

/// The simulation itself failed (NaN, grains flying apart, ...): not the deck's syntax.
class RunError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

} // namespace granula
