#include "input/Expression.h"

#include "core/Error.h"
#include "input/Variables.h"

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <string_view>
#include <vector>

namespace granula {

namespace {

constexpr int max_nesting = 200; ///< parentheses/functions deeper than this are refused

enum class Op { none, add, sub, mul, div, mod, pow, eq, ne, lt, le, gt, ge, land, lor, lxor };

int precedence(Op op) {
    switch (op) {
    case Op::lor:
    case Op::lxor:
        return 1;
    case Op::land:
        return 2;
    case Op::eq:
    case Op::ne:
        return 3;
    case Op::lt:
    case Op::le:
    case Op::gt:
    case Op::ge:
        return 4;
    case Op::add:
    case Op::sub:
        return 5;
    case Op::mul:
    case Op::div:
    case Op::mod:
        return 6;
    case Op::pow:
        return 7;
    case Op::none:
        break;
    }
    return 0;
}

bool is_alpha(char c) {
    return std::isalpha(static_cast<unsigned char>(c)) != 0;
}
bool is_digit(char c) {
    return std::isdigit(static_cast<unsigned char>(c)) != 0;
}
bool is_alnum(char c) {
    return std::isalnum(static_cast<unsigned char>(c)) != 0;
}
bool is_space(char c) {
    return std::isspace(static_cast<unsigned char>(c)) != 0;
}

/// Scans a number as LAMMPS does: digits and dots, then an optional exponent; atof() of it.
double scan_number(const std::string& s, std::size_t& i) {
    const std::size_t start = i++;
    while (i < s.size() && (is_digit(s[i]) || s[i] == '.')) ++i;
    if (i < s.size() && (s[i] == 'e' || s[i] == 'E')) {
        ++i;
        if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
        while (i < s.size() && is_digit(s[i])) ++i;
    }
    return std::atof(s.substr(start, i - start).c_str());
}

/// Binary operator at s[i] (i advanced past it), Op::none when s[i] is not an operator start.
/// Throws for a malformed operator ("=", "&", "|x").
Op scan_operator(const std::string& s, std::size_t& i, const char* what) {
    auto next = [&](char c) { return i + 1 < s.size() && s[i + 1] == c; };
    Op op = Op::none;
    switch (s[i]) {
    case '+':
        op = Op::add;
        break;
    case '-':
        op = Op::sub;
        break;
    case '*':
        op = Op::mul;
        break;
    case '/':
        op = Op::div;
        break;
    case '%':
        op = Op::mod;
        break;
    case '^':
        op = Op::pow;
        break;
    case '=':
        if (!next('='))
            throw InputError(std::string("Invalid syntax in ") + what + ": '=' (use ==)");
        op = Op::eq;
        ++i;
        break;
    case '!':
        if (!next('=')) return Op::none; // a '!' where an operator is expected: caller's error
        op = Op::ne;
        ++i;
        break;
    case '<':
        if (next('=')) {
            op = Op::le;
            ++i;
        } else
            op = Op::lt;
        break;
    case '>':
        if (next('=')) {
            op = Op::ge;
            ++i;
        } else
            op = Op::gt;
        break;
    case '&':
        if (!next('&'))
            throw InputError(std::string("Invalid syntax in ") + what + ": '&' (use &&)");
        op = Op::land;
        ++i;
        break;
    case '|':
        if (next('|'))
            op = Op::lor;
        else if (next('^'))
            op = Op::lxor;
        else
            throw InputError(std::string("Invalid syntax in ") + what + ": '|' (use || or |^)");
        ++i;
        break;
    default:
        return Op::none;
    }
    ++i;
    return op;
}

double apply_numeric(Op op, double a, double b) {
    switch (op) {
    case Op::add:
        return a + b;
    case Op::sub:
        return a - b;
    case Op::mul:
        return a * b;
    case Op::div:
        if (b == 0.0) throw InputError("Divide by 0 in variable formula");
        return a / b;
    case Op::mod:
        if (b == 0.0) throw InputError("Modulo 0 in variable formula");
        return std::fmod(a, b);
    case Op::pow:
        if (b == 0.0) return 1.0;
        if (a == 0.0 && b < 0.0) throw InputError("Invalid power expression in variable formula");
        return std::pow(a, b);
    case Op::eq:
        return a == b ? 1.0 : 0.0;
    case Op::ne:
        return a != b ? 1.0 : 0.0;
    case Op::lt:
        return a < b ? 1.0 : 0.0;
    case Op::le:
        return a <= b ? 1.0 : 0.0;
    case Op::gt:
        return a > b ? 1.0 : 0.0;
    case Op::ge:
        return a >= b ? 1.0 : 0.0;
    case Op::land:
        return (a != 0.0 && b != 0.0) ? 1.0 : 0.0;
    case Op::lor:
        return (a != 0.0 || b != 0.0) ? 1.0 : 0.0;
    case Op::lxor:
        return ((a == 0.0) != (b == 0.0)) ? 1.0 : 0.0;
    case Op::none:
        break;
    }
    return 0.0;
}

// ---------------------------------------------------------------------------------------------
class FormulaParser {
public:
    FormulaParser(const std::string& s, Variables& vars, ExpressionContext* ctx)
        : s_(s), vars_(vars), ctx_(ctx) {}

    double run() {
        double v = expression(1);
        skip();
        if (i_ < s_.size()) {
            if (s_[i_] == ')') fail("Unbalanced parentheses in variable formula");
            syntax();
        }
        return v;
    }

private:
    [[noreturn]] void fail(const std::string& message) const {
        throw InputError(message + " '" + s_ + "'");
    }
    [[noreturn]] void syntax() const {
        if (i_ < s_.size())
            throw InputError("Invalid syntax in variable formula '" + s_ + "' at '" +
                             s_.substr(i_) + "'");
        throw InputError("Invalid syntax in variable formula '" + s_ + "': it ends too early");
    }
    void skip() {
        while (i_ < s_.size() && is_space(s_[i_])) ++i_;
    }

    double expression(int min_prec) {
        double lhs = unary();
        for (;;) {
            skip();
            if (i_ >= s_.size() || s_[i_] == ')' || s_[i_] == ',') return lhs;
            std::size_t save = i_;
            Op op = scan_operator(s_, i_, "variable formula");
            if (op == Op::none) syntax();
            const int p = precedence(op);
            if (p < min_prec) {
                i_ = save;
                return lhs;
            }
            double rhs = expression(p + 1);
            lhs = apply_numeric(op, lhs, rhs);
        }
    }

    double unary() {
        skip();
        if (i_ < s_.size() && s_[i_] == '-') {
            ++i_;
            Nest nest(*this);
            return -unary();
        }
        if (i_ < s_.size() && s_[i_] == '!' && !(i_ + 1 < s_.size() && s_[i_ + 1] == '=')) {
            ++i_;
            Nest nest(*this);
            return unary() == 0.0 ? 1.0 : 0.0;
        }
        return primary();
    }

    struct Nest {
        explicit Nest(FormulaParser& p) : parser(p) {
            if (++parser.depth_ > max_nesting)
                parser.fail("Variable formula nested too deeply (more than 200 levels)");
        }
        ~Nest() { --parser.depth_; }
        FormulaParser& parser;
    };

    double primary() {
        skip();
        if (i_ >= s_.size()) syntax();
        const char c = s_[i_];
        if (c == '(') {
            Nest nest(*this);
            ++i_;
            skip();
            if (i_ < s_.size() && s_[i_] == ')') syntax();
            double v = expression(1);
            skip();
            if (i_ >= s_.size() || s_[i_] != ')')
                fail("Unbalanced parentheses in variable formula");
            ++i_;
            return v;
        }
        if (is_digit(c) || c == '.') return scan_number(s_, i_);
        if (is_alpha(c)) return word();
        syntax();
    }

    /// The integer inside [...] right after a reference (i_ on the '[').
    int bracket_index(const std::string& word) {
        const std::size_t close = s_.find(']', i_);
        if (close == std::string::npos) fail("Unbalanced brackets in variable formula");
        const std::string inside = s_.substr(i_ + 1, close - i_ - 1);
        bool digits = !inside.empty() && inside.size() < 10;
        for (char d : inside) digits = digits && is_digit(d);
        if (!digits || std::atoi(inside.c_str()) <= 0)
            throw InputError("Index between variable brackets must be a positive integer in '" +
                             word + "[" + inside + "]'");
        i_ = close + 1;
        return std::atoi(inside.c_str());
    }

    double word() {
        const std::size_t start = i_;
        while (i_ < s_.size() && (is_alnum(s_[i_]) || s_[i_] == '_')) ++i_;
        const std::string w = s_.substr(start, i_ - start);

        if (w.size() > 2 && (w[0] == 'c' || w[0] == 'f') && w[1] == '_') {
            int index = 0;
            if (i_ < s_.size() && s_[i_] == '[') index = bracket_index(w);
            if (!ctx_)
                throw InputError("Variable evaluation before simulation box is defined: '" + w +
                                 "' needs a simulation");
            return ctx_->reference(w[0], w.substr(2), index);
        }
        if (w.size() > 2 && w[0] == 'v' && w[1] == '_') {
            if (i_ < s_.size() && s_[i_] == '[')
                throw InputError("Variable '" + w.substr(2) +
                                 "' is not a vector-style variable: '" + w + "[...]' is invalid");
            return vars_.formula_value(w.substr(2), ctx_);
        }
        if (i_ < s_.size() && s_[i_] == '(') return function(w);

        if (w == "PI") return 3.14159265358979323846;
        if (w == "version") return 20210929; // the LAMMPS version whose language we follow
        if (w == "yes" || w == "on" || w == "true") return 1.0;
        if (w == "no" || w == "off" || w == "false") return 0.0;
        if (!ctx_)
            throw InputError("Variable evaluation before simulation box is defined: thermo "
                             "keyword '" +
                             w + "' needs a simulation");
        std::optional<double> v = ctx_->keyword(w);
        if (!v)
            throw InputError("Invalid thermo keyword '" + w + "' in variable formula '" + s_ + "'");
        return *v;
    }

    double current_step() {
        if (!ctx_) return 0.0;
        return ctx_->current_step();
    }

    double function(const std::string& name) {
        Nest nest(*this);
        ++i_; // '('
        std::vector<double> a;
        skip();
        if (i_ < s_.size() && s_[i_] == ')')
            ++i_;
        else {
            for (;;) {
                a.push_back(expression(1));
                skip();
                if (i_ >= s_.size()) fail("Unbalanced parentheses in variable formula");
                if (s_[i_] == ',') {
                    ++i_;
                    continue;
                }
                if (s_[i_] == ')') {
                    ++i_;
                    break;
                }
                syntax();
            }
        }
        auto need = [&](std::size_t n) {
            if (a.size() != n)
                throw InputError("Invalid math function in variable formula: " + name +
                                 "() takes " + std::to_string(n) +
                                 (n == 1 ? " argument" : " arguments") + ", got " +
                                 std::to_string(a.size()));
        };
        auto one = [&](double (*f)(double)) {
            need(1);
            return f(a[0]);
        };
        if (name == "sqrt") {
            need(1);
            if (a[0] < 0.0) throw InputError("Sqrt of negative value in variable formula");
            return std::sqrt(a[0]);
        }
        if (name == "exp") return one([](double x) { return std::exp(x); });
        if (name == "ln" || name == "log") {
            need(1);
            if (a[0] <= 0.0) throw InputError("Log of zero/negative value in variable formula");
            return name == "ln" ? std::log(a[0]) : std::log10(a[0]);
        }
        if (name == "abs") return one([](double x) { return std::fabs(x); });
        if (name == "sin") return one([](double x) { return std::sin(x); });
        if (name == "cos") return one([](double x) { return std::cos(x); });
        if (name == "tan") return one([](double x) { return std::tan(x); });
        if (name == "asin" || name == "acos") {
            need(1);
            if (a[0] < -1.0 || a[0] > 1.0)
                throw InputError(std::string(name == "asin" ? "Arcsin" : "Arccos") +
                                 " of invalid value in variable formula");
            return name == "asin" ? std::asin(a[0]) : std::acos(a[0]);
        }
        if (name == "atan") return one([](double x) { return std::atan(x); });
        if (name == "atan2") {
            need(2);
            return std::atan2(a[0], a[1]);
        }
        if (name == "ceil") return one([](double x) { return std::ceil(x); });
        if (name == "floor") return one([](double x) { return std::floor(x); });
        if (name == "round") return one([](double x) { return std::floor(x + 0.5); });
        if (name == "ternary") {
            need(3);
            return a[0] != 0.0 ? a[1] : a[2];
        }
        if (name == "random" || name == "normal") {
            need(3);
            if (name == "normal" && a[1] < 0.0)
                throw InputError("Invalid math function in variable formula: normal() with a "
                                 "negative sigma");
            const double seed = a[2];
            if (!(seed > 0.0 && seed <= 900000000.0))
                throw InputError("Invalid math function in variable formula: " + name +
                                 "() needs a seed between 1 and 900000000");
            MarsagliaRandom& rng = vars_.random(static_cast<int>(seed));
            if (name == "random") return rng.uniform() * (a[1] - a[0]) + a[0];
            return a[0] + a[1] * rng.gaussian();
        }
        auto as_int = [](double x) {
            if (!(x > -9.2e18 && x < 9.2e18)) return 0LL;
            return static_cast<long long>(x);
        };
        if (name == "stagger") {
            need(2);
            const long long x = as_int(a[0]), y = as_int(a[1]);
            if (x <= 0 || y <= 0 || x <= y)
                throw InputError("Invalid math function in variable formula: stagger(x,y) needs "
                                 "x > y > 0");
            const long long step = as_int(current_step());
            const long long lower = step / x * x;
            return static_cast<double>(step - lower < y ? lower + y : lower + x);
        }
        if (name == "logfreq") {
            need(3);
            const long long x = as_int(a[0]), y = as_int(a[1]), z = as_int(a[2]);
            if (x <= 0 || y <= 0 || z <= 0 || y >= z)
                throw InputError("Invalid math function in variable formula: logfreq(x,y,z) "
                                 "needs x, y, z > 0 and y < z");
            const long long step = as_int(current_step());
            if (step < x) return static_cast<double>(x);
            long long lower = x;
            while (step >= z * lower && lower < 1'000'000'000'000'000LL) lower *= z;
            const long long multiple = step / lower;
            return static_cast<double>(multiple < y ? (multiple + 1) * lower : lower * z);
        }
        if (name == "stride") {
            need(3);
            const long long x = as_int(a[0]), y = as_int(a[1]), z = as_int(a[2]);
            if (x < 0 || y < 0 || z <= 0 || x > y)
                throw InputError("Invalid math function in variable formula: stride(x,y,z) "
                                 "needs 0 <= x <= y and z > 0");
            const long long step = as_int(current_step());
            const double never = 9.2233720368547758e18;
            if (step < x) return static_cast<double>(x);
            if (step < y) {
                const long long v = x + (step - x) / z * z + z;
                return v > y ? never : static_cast<double>(v);
            }
            return never;
        }
        if (name == "ramp" || name == "vdisplace" || name == "swiggle" || name == "cwiggle") {
            // LAMMPS's definitions, from the run's first step (update->beginstep)
            const auto run = ctx_ ? ctx_->run_window() : std::nullopt;
            if (!run) throw InputError("Cannot use " + name + " in variable formula between runs");
            const double since = current_step() - run->first_step;
            if (name == "ramp") {
                need(2);
                const double span = run->last_step - run->first_step;
                return a[0] + (a[1] - a[0]) * (span > 0 ? since / span : 0.0);
            }
            if (name == "vdisplace") {
                need(2);
                return a[0] + a[1] * run->dt * since;
            }
            need(3);
            if (a[2] == 0.0)
                throw InputError("Invalid math function in variable formula: " + name +
                                 "(x,y,z) needs a period z != 0");
            const double phase = 2.0 * M_PI / a[2] * run->dt * since;
            return name == "swiggle" ? a[0] + a[1] * std::sin(phase)
                                     : a[0] + a[1] * (1.0 - std::cos(phase));
        }
        throw InputError("Invalid math/group/special function '" + name +
                         "()' in variable formula '" + s_ + "'");
    }

    const std::string& s_;
    Variables& vars_;
    ExpressionContext* ctx_;
    std::size_t i_ = 0;
    int depth_ = 0;
};

// ---------------------------------------------------------------------------------------------
struct BoolValue {
    bool is_string = false;
    double value = 0.0;
    std::string text;
};

class BooleanParser {
public:
    explicit BooleanParser(const std::string& s) : s_(s) {}

    double run() {
        BoolValue v = expression(1);
        skip();
        if (i_ < s_.size()) fail();
        if (v.is_string) fail();
        return v.value;
    }

private:
    [[noreturn]] void fail() const {
        throw InputError("Invalid Boolean syntax in if command: '" + s_ + "'");
    }
    void skip() {
        while (i_ < s_.size() && is_space(s_[i_])) ++i_;
    }

    BoolValue expression(int min_prec) {
        BoolValue lhs = unary();
        for (;;) {
            skip();
            if (i_ >= s_.size() || s_[i_] == ')') return lhs;
            const std::size_t save = i_;
            Op op = scan_operator(s_, i_, "if command");
            // arithmetic is not part of LAMMPS's Boolean grammar
            if (op == Op::none || precedence(op) >= 5) fail();
            const int p = precedence(op);
            if (p < min_prec) {
                i_ = save;
                return lhs;
            }
            BoolValue rhs = expression(p + 1);
            lhs = apply(op, lhs, rhs);
        }
    }

    BoolValue apply(Op op, const BoolValue& a, const BoolValue& b) const {
        BoolValue r;
        if (op == Op::eq || op == Op::ne) {
            if (a.is_string != b.is_string) fail();
            const bool equal = a.is_string ? a.text == b.text : a.value == b.value;
            r.value = (equal == (op == Op::eq)) ? 1.0 : 0.0;
            return r;
        }
        if (a.is_string || b.is_string) fail();
        r.value = apply_numeric(op, a.value, b.value);
        return r;
    }

    BoolValue unary() {
        skip();
        if (i_ < s_.size() && s_[i_] == '!' && !(i_ + 1 < s_.size() && s_[i_ + 1] == '=')) {
            ++i_;
            if (++depth_ > max_nesting) fail();
            BoolValue v = unary();
            --depth_;
            if (v.is_string) fail();
            v.value = v.value == 0.0 ? 1.0 : 0.0;
            return v;
        }
        return primary();
    }

    BoolValue primary() {
        skip();
        if (i_ >= s_.size()) fail();
        const char c = s_[i_];
        BoolValue v;
        if (c == '(') {
            if (++depth_ > max_nesting) fail();
            ++i_;
            v = expression(1);
            skip();
            if (i_ >= s_.size() || s_[i_] != ')') fail();
            ++i_;
            --depth_;
            if (v.is_string) fail();
            return v;
        }
        if (is_digit(c) || c == '.' || c == '-') {
            v.value = scan_number(s_, i_);
            return v;
        }
        if (is_alpha(c)) {
            const std::size_t start = i_;
            while (i_ < s_.size() && (is_alnum(s_[i_]) || s_[i_] == '_' || s_[i_] == '/')) ++i_;
            v.is_string = true;
            v.text = s_.substr(start, i_ - start);
            return v;
        }
        fail();
    }

    const std::string& s_;
    std::size_t i_ = 0;
    int depth_ = 0;
};

} // namespace

double evaluate_formula(const std::string& formula, Variables& variables,
                        ExpressionContext* context) {
    return FormulaParser(formula, variables, context).run();
}

double evaluate_boolean(const std::string& test) {
    return BooleanParser(test).run();
}

// ---------------------------------------------------------------------------------------------
MarsagliaRandom::MarsagliaRandom(int seed) {
    if (seed <= 0 || seed > 900000000)
        throw InputError("Invalid seed " + std::to_string(seed) + " for the random generator");
    const int ij = (seed - 1) / 30082;
    int kl = (seed - 1) - 30082 * ij;
    int i = (ij / 177) % 177 + 2;
    int j = ij % 177 + 2;
    int k = (kl / 169) % 178 + 1;
    int l = kl % 169;
    for (int ii = 1; ii <= 97; ++ii) {
        double s = 0.0, t = 0.5;
        for (int jj = 1; jj <= 24; ++jj) {
            const int m = ((i * j) % 179) * k % 179;
            i = j;
            j = k;
            k = m;
            l = (53 * l + 1) % 169;
            if ((l * m) % 64 >= 32) s += t;
            t *= 0.5;
        }
        u_[ii] = s;
    }
    c_ = 362436.0 / 16777216.0;
    cd_ = 7654321.0 / 16777216.0;
    cm_ = 16777213.0 / 16777216.0;
    uniform();
}

double MarsagliaRandom::uniform() {
    double uni = u_[i97_] - u_[j97_];
    if (uni < 0.0) uni += 1.0;
    u_[i97_] = uni;
    if (--i97_ == 0) i97_ = 97;
    if (--j97_ == 0) j97_ = 97;
    c_ -= cd_;
    if (c_ < 0.0) c_ += cm_;
    uni -= c_;
    if (uni < 0.0) uni += 1.0;
    return uni;
}

double MarsagliaRandom::gaussian() {
    if (saved_) {
        saved_ = false;
        return second_;
    }
    double v1, v2, rsq;
    do {
        v1 = 2.0 * uniform() - 1.0;
        v2 = 2.0 * uniform() - 1.0;
        rsq = v1 * v1 + v2 * v2;
    } while (rsq >= 1.0 || rsq == 0.0);
    const double fac = std::sqrt(-2.0 * std::log(rsq) / rsq);
    second_ = v1 * fac;
    saved_ = true;
    return v2 * fac;
}

} // namespace granula
