#pragma once
// printf-style number formatting as LAMMPS does it, but safe: a user's format string is parsed
// here and never handed to printf whole, so "%s" or "%n" in a deck cannot crash the program.
//
//   "%.15g"  equal-style and internal-style variables substituted with ${name}
//   "%.20g"  immediate variables $(expr) without a format
//   $(expr:%.3f), variable NAME format VAR "%10.4e": LAMMPS accepts a format only when it holds
//            a conversion matching %[0-9 ]*\.[0-9]+[efgEFG] (so "%g" and "%-8.3f" are refused).
#include <string>

namespace granula {

/// snprintf(fmt, value) for a fixed, known-good format such as "%.15g".
std::string format_fixed(const char* fmt, double value);

/// True when `fmt` holds a conversion LAMMPS accepts for a variable ("%[0-9 ]*.[0-9]+[efgEFG]").
bool lammps_float_format_ok(const std::string& fmt);

/// Formats `value` with a user's printf format: literal text and "%%" are copied, the first
/// conversion gets `value`, any further conversion gets 0 (what LAMMPS's printf happens to give).
/// Floating conversions (e f g E F G a A) take the value as a double; integer conversions
/// (d i u o x X, any length modifier) take it as a long long. Anything else ("%s", "%n", "*")
/// throws InputError quoting the format.
std::string format_user(const std::string& fmt, double value);

/// Like format_user, but the value is an integer (thermo's integer columns): floating
/// conversions get it converted to double.
std::string format_user_int(const std::string& fmt, long long value);

/// Checks a user's format for format_user (throws InputError quoting it when unusable).
void check_user_format(const std::string& fmt, const std::string& what);

} // namespace granula
