#include "input/Variables.h"

#include "core/Error.h"
#include "core/Parse.h"
#include "input/Format.h"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cstdlib>

namespace granula {

namespace {

const char* style_name(VariableStyle s) {
    switch (s) {
    case VariableStyle::index:
        return "index";
    case VariableStyle::loop:
        return "loop";
    case VariableStyle::world:
        return "world";
    case VariableStyle::universe:
        return "universe";
    case VariableStyle::uloop:
        return "uloop";
    case VariableStyle::string:
        return "string";
    case VariableStyle::getenv:
        return "getenv";
    case VariableStyle::format:
        return "format";
    case VariableStyle::equal:
        return "equal";
    case VariableStyle::internal:
        return "internal";
    }
    return "?";
}

bool counted_style(VariableStyle s) {
    return s == VariableStyle::index || s == VariableStyle::loop || s == VariableStyle::world ||
           s == VariableStyle::universe || s == VariableStyle::uloop;
}

[[noreturn]] void illegal(const std::string& why) {
    throw InputError("Illegal variable command: " + why);
}

long long loop_bound(const std::string& word) {
    // LAMMPS: "Expected integer parameter instead of 'x' in input script or data file"
    bool ok = !word.empty() && word.size() < 19;
    for (std::size_t k = 0; k < word.size(); ++k)
        ok = ok && (std::isdigit(static_cast<unsigned char>(word[k])) ||
                    (k == 0 && (word[k] == '-' || word[k] == '+') && word.size() > 1));
    if (!ok)
        throw InputError("Expected integer parameter instead of '" + word +
                         "' in variable loop command");
    return std::atoll(word.c_str());
}

int digits_of(long long n) {
    int d = 1;
    if (n < 0) {
        ++d;
        n = -n;
    }
    while (n >= 10) {
        n /= 10;
        ++d;
    }
    return d;
}

} // namespace

std::size_t Variable::count() const {
    if (style == VariableStyle::loop || style == VariableStyle::uloop)
        return static_cast<std::size_t>(last - first + 1);
    return data.size();
}

void check_variable_name(const std::string& name) {
    bool ok = !name.empty();
    for (char c : name) ok = ok && (std::isalnum(static_cast<unsigned char>(c)) || c == '_');
    if (!ok)
        throw InputError("Variable name '" + name +
                         "' must have only alphanumeric characters or underscores");
}

namespace {

/// The names a variable's text refers to: v_NAME, ${NAME} and $X.
std::vector<std::string> referenced_names(const Variable& v) {
    std::vector<std::string> names;
    const auto word = [](char c) {
        return std::isalnum(static_cast<unsigned char>(c)) || c == '_';
    };
    for (const std::string& text : v.data)
        for (std::size_t i = 0; i < text.size(); ++i) {
            std::size_t first = std::string::npos, last = 0;
            if (text.compare(i, 2, "v_") == 0 && (i == 0 || !word(text[i - 1]))) {
                first = i + 2;
                last = first;
                while (last < text.size() && word(text[last])) ++last;
            } else if (text[i] == '$' && i + 1 < text.size()) {
                if (text[i + 1] == '{') {
                    first = i + 2;
                    last = text.find('}', first);
                    if (last == std::string::npos) last = text.size();
                } else if (text[i + 1] != '(') {
                    first = i + 1;
                    last = i + 2;
                }
            }
            if (first != std::string::npos && last > first)
                names.push_back(text.substr(first, last - first));
        }
    return names;
}

/// Whether `name`'s definition reaches `name` again through the texts of the variables it refers
/// to: a true cycle, as opposed to a long chain.
bool refers_to_itself(const Variables& vars, const std::string& name) {
    std::vector<std::string> todo{name}, seen;
    while (!todo.empty()) {
        const std::string current = todo.back();
        todo.pop_back();
        const Variable* v = vars.find(current);
        if (!v) continue;
        for (const std::string& next : referenced_names(*v)) {
            if (next == name) return true;
            if (std::find(seen.begin(), seen.end(), next) == seen.end()) {
                seen.push_back(next);
                todo.push_back(next);
            }
        }
    }
    return false;
}

} // namespace

Variables::DepthGuard::DepthGuard(Variables& v, const std::string& name) : vars(v) {
    constexpr int limit = 64;
    if (++vars.depth_ > limit) {
        --vars.depth_;
        if (refers_to_itself(vars, name))
            throw InputError("Variable '" + name + "' is defined through itself");
        throw InputError("Variable '" + name + "' is nested too deep: variables evaluating one " +
                         "another reached the nesting limit of " + std::to_string(limit) +
                         " levels (no variable here refers to itself; shorten the chain)");
    }
}

const Variable* Variables::find(const std::string& name) const {
    auto it = vars_.find(name);
    return it == vars_.end() ? nullptr : &it->second;
}

std::vector<std::string> Variables::names() const {
    std::vector<std::string> out;
    for (const auto& [name, v] : vars_) out.push_back(name);
    return out;
}

void Variables::set_index(const std::string& name, const std::vector<std::string>& values) {
    check_variable_name(name);
    if (values.empty()) illegal("index-style variable '" + name + "' needs at least one value");
    if (has(name)) return;
    Variable v;
    v.style = VariableStyle::index;
    v.data = values;
    vars_[name] = std::move(v);
}

void Variables::set_internal(const std::string& name, double value) {
    check_variable_name(name);
    auto it = vars_.find(name);
    if (it != vars_.end() && it->second.style != VariableStyle::internal)
        throw InputError("Cannot redefine variable '" + name + "' as a different style");
    Variable& v = vars_[name];
    v.style = VariableStyle::internal;
    v.value = value;
}

void Variables::command(const std::vector<std::string>& args) {
    if (args.size() < 2)
        illegal("usage is variable NAME STYLE args (styles: delete index loop world universe "
                "uloop string getenv format equal internal)");
    const std::string& name = args[0];
    const std::string& style = args[1];
    const std::size_t narg = args.size();
    auto existing = vars_.find(name);
    const bool exists = existing != vars_.end();
    auto same_style_or_throw = [&](VariableStyle s) {
        if (exists && existing->second.style != s)
            throw InputError("Cannot redefine variable as a different style: '" + name + "' is " +
                             style_name(existing->second.style) + "-style, not " + style_name(s));
    };

    if (style == "delete") {
        if (narg != 2) illegal("variable NAME delete takes no more arguments");
        vars_.erase(name);
        return;
    }
    check_variable_name(name);

    if (style == "index" || style == "universe") {
        if (narg < 3) illegal(style + "-style variable '" + name + "' needs at least one value");
        if (exists) return;
        Variable v;
        v.style = style == "index" ? VariableStyle::index : VariableStyle::universe;
        v.data.assign(args.begin() + 2, args.end());
        vars_[name] = std::move(v);
    } else if (style == "world") {
        // one partition: exactly one value
        if (narg != 3)
            illegal("world-style variable '" + name + "' needs one value per partition (1)");
        if (exists) return;
        Variable v;
        v.style = VariableStyle::world;
        v.data.assign(args.begin() + 2, args.end());
        vars_[name] = std::move(v);
    } else if (style == "loop" || style == "uloop") {
        if (narg < 3 || narg > 5)
            illegal("usage is variable NAME loop N [pad] or loop N1 N2 [pad]");
        if (exists) return;
        Variable v;
        v.style = style == "loop" ? VariableStyle::loop : VariableStyle::uloop;
        bool pad = false;
        if (narg == 3) {
            v.first = 1;
            v.last = loop_bound(args[2]);
            if (v.last <= 0) illegal("loop count must be positive, got '" + args[2] + "'");
        } else if (narg == 4 && args[3] == "pad") {
            v.first = 1;
            v.last = loop_bound(args[2]);
            if (v.last <= 0) illegal("loop count must be positive, got '" + args[2] + "'");
            pad = true;
        } else {
            if (style == "uloop") illegal("usage is variable NAME uloop N [pad]");
            v.first = loop_bound(args[2]);
            v.last = loop_bound(args[3]);
            if (v.first > v.last || v.last <= 0)
                illegal("loop range " + args[2] + " " + args[3] + " is empty");
            if (narg == 5) {
                if (args[4] != "pad") illegal("expected 'pad', got '" + args[4] + "'");
                pad = true;
            }
        }
        v.pad = pad ? digits_of(v.last) : 0;
        vars_[name] = std::move(v);
    } else if (style == "string") {
        if (narg != 3)
            illegal("string-style variable '" + name +
                    "' takes exactly one string (quote it if it has spaces)");
        same_style_or_throw(VariableStyle::string);
        Variable v;
        v.style = VariableStyle::string;
        v.data = {args[2]};
        vars_[name] = std::move(v);
    } else if (style == "getenv") {
        if (narg != 3) illegal("usage is variable NAME getenv ENVVAR");
        same_style_or_throw(VariableStyle::getenv);
        Variable v;
        v.style = VariableStyle::getenv;
        v.data = {args[2]};
        vars_[name] = std::move(v);
    } else if (style == "format") {
        if (narg != 4) illegal("usage is variable NAME format VARIABLE FORMAT");
        same_style_or_throw(VariableStyle::format);
        if (!lammps_float_format_ok(args[3]))
            throw InputError("Incorrect conversion in format string '" + args[3] +
                             "': expected %[width].<precision> then f, g or e, as %.6g");
        check_user_format(args[3], "variable " + name);
        Variable v;
        v.style = VariableStyle::format;
        v.data = {args[2], args[3]};
        vars_[name] = std::move(v);
    } else if (style == "equal") {
        if (narg != 3)
            illegal("equal-style variable '" + name +
                    "' takes exactly one formula (quote it if it has spaces)");
        same_style_or_throw(VariableStyle::equal);
        Variable v;
        v.style = VariableStyle::equal;
        v.data = {args[2]};
        vars_[name] = std::move(v);
    } else if (style == "internal") {
        if (narg != 3) illegal("usage is variable NAME internal VALUE");
        same_style_or_throw(VariableStyle::internal);
        const double value = parse_double(args[2], "internal-style variable " + name);
        if (exists) return; // LAMMPS 29Sep2021 keeps the first value
        Variable v;
        v.style = VariableStyle::internal;
        v.value = value;
        vars_[name] = std::move(v);
    } else if (style == "file" || style == "atomfile" || style == "atom" || style == "vector" ||
               style == "python" || style == "timer") {
        throw InputError("Variable style '" + style +
                         "' is not supported by Granula. Valid styles are: delete index loop "
                         "world universe uloop string getenv format equal internal");
    } else {
        throw InputError("Unknown variable style '" + style +
                         "'. Valid styles are: delete index loop world universe uloop string "
                         "getenv format equal internal");
    }
}

std::optional<std::string> Variables::retrieve(const std::string& name,
                                               ExpressionContext* context) {
    auto it = vars_.find(name);
    if (it == vars_.end()) return std::nullopt;
    Variable& v = it->second;
    switch (v.style) {
    case VariableStyle::index:
    case VariableStyle::world:
    case VariableStyle::universe:
    case VariableStyle::string:
        return v.data[v.which];
    case VariableStyle::loop:
    case VariableStyle::uloop: {
        const long long n = v.first + static_cast<long long>(v.which);
        char buf[64];
        if (v.pad)
            std::snprintf(buf, sizeof buf, "%0*lld", v.pad, n);
        else
            std::snprintf(buf, sizeof buf, "%lld", n);
        return std::string(buf);
    }
    case VariableStyle::getenv: {
        const char* e = std::getenv(v.data[0].c_str());
        return std::string(e ? e : "");
    }
    case VariableStyle::equal: {
        DepthGuard guard(*this, name);
        const std::string formula = v.data[0]; // copy: evaluation may redefine variables
        return format_fixed("%.15g", evaluate_formula(formula, *this, context));
    }
    case VariableStyle::internal:
        return format_fixed("%.15g", v.value);
    case VariableStyle::format: {
        DepthGuard guard(*this, name);
        const std::string target = v.data[0], fmt = v.data[1];
        if (!is_equal_style(target)) return std::nullopt;
        return format_user(fmt, value(target, context));
    }
    }
    return std::nullopt;
}

bool Variables::is_equal_style(const std::string& name) const {
    const Variable* v = find(name);
    return v && (v->style == VariableStyle::equal || v->style == VariableStyle::internal);
}

double Variables::formula_value(const std::string& name, ExpressionContext* context) {
    const Variable* v = find(name);
    if (!v) throw InputError("Invalid variable reference v_" + name + " in variable formula");
    if (v->style == VariableStyle::internal) return v->value;
    std::optional<std::string> text = retrieve(name, context);
    if (!text)
        throw InputError("Invalid variable evaluation in variable formula: v_" + name +
                         " has no value");
    return std::atof(text->c_str());
}

double Variables::value(const std::string& name, ExpressionContext* context) {
    const Variable* v = find(name);
    if (!v) throw InputError("Variable '" + name + "' does not exist");
    if (v->style == VariableStyle::internal) return v->value;
    if (v->style == VariableStyle::equal) {
        DepthGuard guard(*this, name);
        const std::string formula = v->data[0];
        return evaluate_formula(formula, *this, context);
    }
    std::optional<std::string> text = retrieve(name, context);
    if (!text) throw InputError("Variable '" + name + "' has no value");
    return std::atof(text->c_str());
}

bool Variables::next(const std::vector<std::string>& names) {
    if (names.empty()) throw InputError("Illegal next command: usage is next VARIABLE ...");
    VariableStyle style = VariableStyle::index;
    for (std::size_t k = 0; k < names.size(); ++k) {
        const Variable* v = find(names[k]);
        if (!v) throw InputError("Invalid variable name '" + names[k] + "' in next command");
        if (k == 0)
            style = v->style;
        else if (v->style != style)
            throw InputError("All variables in next command must be same style: '" + names[k] +
                             "' is " + style_name(v->style) + "-style, '" + names[0] + "' " +
                             style_name(style) + "-style");
    }
    if (!counted_style(style))
        throw InputError(std::string("Invalid variable style with next command: '") + names[0] +
                         "' is " + style_name(style) +
                         "-style (next works with index, loop, world, universe, uloop)");
    bool exhausted = false;
    for (const std::string& name : names) {
        auto it = vars_.find(name);
        if (it == vars_.end()) continue; // named twice
        Variable& v = it->second;
        ++v.which;
        if (v.which >= v.count()) {
            exhausted = true;
            vars_.erase(it);
        }
    }
    return exhausted;
}

MarsagliaRandom& Variables::random(int seed) {
    if (!random_) random_ = std::make_unique<MarsagliaRandom>(seed);
    return *random_;
}

} // namespace granula
