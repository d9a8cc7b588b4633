#pragma once
// Reading numbers and keywords out of command arguments, with errors that quote the word.
#include "core/Error.h"

#include <string>
#include <vector>

namespace granula {

/// The words of one command after substitution, quotes removed; args[0] is the first argument,
/// not the command name.
using Args = std::vector<std::string>;

/// A floating-point number, the whole word (LAMMPS accepts 1e4, 1.5, -3, .5); `what` names it.
double parse_double(const std::string& word, const std::string& what);
/// An integer (no fraction, no exponent beyond what fits), the whole word.
long long parse_int(const std::string& word, const std::string& what);
/// yes/no, on/off, true/false, 1/0.
bool parse_bool(const std::string& word, const std::string& what);
/// Throws unless args has at least n words; `usage` is the syntax line shown in the error.
void require_args(const Args& args, std::size_t n, const std::string& usage);
/// Throws for the word at position i when it is not one of the keywords accepted.
[[noreturn]] void unknown_keyword(const std::string& word, const std::string& where,
                                  const std::string& valid);

} // namespace granula
