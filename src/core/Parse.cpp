#include "core/Parse.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>

namespace granula {

double parse_double(const std::string& word, const std::string& what) {
    const char* s = word.c_str();
    char* end = nullptr;
    errno = 0;
    double value = std::strtod(s, &end);
    if (word.empty() || end != s + word.size() || errno == ERANGE || std::isnan(value) ||
        word.find_first_of("xXnN") != std::string::npos)
        throw InputError("Expected a number for " + what + ", got '" + word + "'");
    return value;
}

long long parse_int(const std::string& word, const std::string& what) {
    const char* s = word.c_str();
    char* end = nullptr;
    errno = 0;
    long long value = std::strtoll(s, &end, 10);
    if (word.empty() || end != s + word.size() || errno == ERANGE)
        throw InputError("Expected an integer for " + what + ", got '" + word + "'");
    return value;
}

bool parse_bool(const std::string& word, const std::string& what) {
    if (word == "yes" || word == "on" || word == "true" || word == "1") return true;
    if (word == "no" || word == "off" || word == "false" || word == "0") return false;
    throw InputError("Expected yes or no for " + what + ", got '" + word + "'");
}

void require_args(const Args& args, std::size_t n, const std::string& usage) {
    if (args.size() < n) throw InputError("Illegal command: too few arguments. Usage: " + usage);
}

void unknown_keyword(const std::string& word, const std::string& where, const std::string& valid) {
    throw InputError("Unknown keyword '" + word + "' in " + where +
                     ". Valid keywords are: " + valid);
}

} // namespace granula
