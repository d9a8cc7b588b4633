#include "input/Format.h"

#include "core/Error.h"

#include <cctype>
#include <cstdio>
#include <cstring>
#include <vector>

namespace granula {

namespace {

/// One piece of a parsed format: literal text, or a conversion spec rebuilt for snprintf.
struct Piece {
    bool conversion = false;
    bool floating = false;
    std::string text; ///< literal text, or "%<flags><width>.<prec>" + conversion (no length)
};

std::string snprintf_string(const char* spec, auto value) {
    char buffer[512];
    int n = std::snprintf(buffer, sizeof buffer, spec, value);
    if (n < 0) return {};
    if (static_cast<std::size_t>(n) < sizeof buffer)
        return std::string(buffer, static_cast<std::size_t>(n));
    std::vector<char> big(static_cast<std::size_t>(n) + 1);
    std::snprintf(big.data(), big.size(), spec, value);
    return std::string(big.data(), static_cast<std::size_t>(n));
}

std::vector<Piece> parse_format(const std::string& fmt) {
    std::vector<Piece> pieces;
    std::string literal;
    for (std::size_t i = 0; i < fmt.size();) {
        if (fmt[i] != '%') {
            literal += fmt[i++];
            continue;
        }
        if (i + 1 < fmt.size() && fmt[i + 1] == '%') {
            literal += '%';
            i += 2;
            continue;
        }
        std::size_t j = i + 1;
        std::string spec = "%";
        while (j < fmt.size() && std::strchr("-+ #0", fmt[j])) spec += fmt[j++];
        std::size_t digits = 0;
        while (j < fmt.size() && std::isdigit(static_cast<unsigned char>(fmt[j]))) {
            spec += fmt[j++];
            if (++digits > 3) throw InputError("Format width too large in '" + fmt + "'");
        }
        if (j < fmt.size() && fmt[j] == '.') {
            spec += fmt[j++];
            digits = 0;
            while (j < fmt.size() && std::isdigit(static_cast<unsigned char>(fmt[j]))) {
                spec += fmt[j++];
                if (++digits > 3) throw InputError("Format precision too large in '" + fmt + "'");
            }
        }
        while (j < fmt.size() && std::strchr("hlLqjzt", fmt[j])) ++j; // length: we choose our own
        if (j >= fmt.size())
            throw InputError("Incomplete conversion at the end of format '" + fmt + "'");
        const char c = fmt[j];
        Piece p;
        p.conversion = true;
        if (std::strchr("eEfFgGaA", c)) {
            p.floating = true;
            p.text = spec + c;
        } else if (std::strchr("diouxX", c)) {
            p.floating = false;
            p.text = spec + "ll" + c;
        } else {
            throw InputError(
                std::string("Invalid conversion '%") + c + "' in format '" + fmt +
                "': only numeric conversions (d i u o x X e E f F g G a A) are allowed");
        }
        if (!literal.empty()) pieces.push_back(Piece{false, false, literal});
        literal.clear();
        pieces.push_back(p);
        j += 1;
        i = j;
    }
    if (!literal.empty()) pieces.push_back(Piece{false, false, literal});
    return pieces;
}

template <class T> std::string render(const std::string& fmt, T value) {
    std::string out;
    bool first = true;
    for (const Piece& p : parse_format(fmt)) {
        if (!p.conversion) {
            out += p.text;
            continue;
        }
        if (p.floating)
            out += snprintf_string(p.text.c_str(), first ? static_cast<double>(value) : 0.0);
        else {
            long long v = 0;
            if (first) {
                if constexpr (std::is_floating_point_v<T>) {
                    // Values out of range of long long would be undefined behaviour.
                    if (value >= -9.2e18 && value <= 9.2e18)
                        v = static_cast<long long>(value);
                    else
                        v = value < 0 ? -9'200'000'000'000'000'000LL : 9'200'000'000'000'000'000LL;
                } else {
                    v = static_cast<long long>(value);
                }
            }
            out += snprintf_string(p.text.c_str(), v);
        }
        first = false;
    }
    return out;
}

} // namespace

std::string format_fixed(const char* fmt, double value) {
    return snprintf_string(fmt, value);
}

bool lammps_float_format_ok(const std::string& fmt) {
    // search for %[0-9 ]*\.[0-9]+[efgEFG] anywhere in the string
    for (std::size_t i = 0; i < fmt.size(); ++i) {
        if (fmt[i] != '%') continue;
        std::size_t j = i + 1;
        while (j < fmt.size() &&
               (std::isdigit(static_cast<unsigned char>(fmt[j])) || fmt[j] == ' '))
            ++j;
        if (j >= fmt.size() || fmt[j] != '.') continue;
        ++j;
        std::size_t k = j;
        while (k < fmt.size() && std::isdigit(static_cast<unsigned char>(fmt[k]))) ++k;
        if (k == j || k >= fmt.size()) continue;
        if (std::strchr("efgEFG", fmt[k])) return true;
    }
    return false;
}

void check_user_format(const std::string& fmt, const std::string& what) {
    try {
        bool any = false;
        for (const Piece& p : parse_format(fmt)) any = any || p.conversion;
        if (!any) throw InputError("no conversion such as %g or %d");
    } catch (const InputError& e) {
        throw InputError("Invalid format '" + fmt + "' for " + what + ": " + e.what());
    }
}

std::string format_user(const std::string& fmt, double value) {
    return render(fmt, value);
}

std::string format_user_int(const std::string& fmt, long long value) {
    return render(fmt, value);
}

} // namespace granula
