#include "output/Thermo.h"

#include "core/Error.h"
#include "input/Format.h"
#include "output/Output.h"
#include "run/Simulation.h"

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <map>

namespace granula {

namespace {

const std::vector<std::string> default_keywords = {"step", "time", "ke"};

/// Splits "c_ID[3]" into kind 'c', id "ID", index 3 (0 when no brackets); false when not a
/// c_/f_/v_ reference. Throws for a malformed index.
bool split_reference(const std::string& kw, char& kind, std::string& id, int& index) {
    if (kw.size() < 3 || kw[1] != '_' || (kw[0] != 'c' && kw[0] != 'f' && kw[0] != 'v'))
        return false;
    kind = kw[0];
    index = 0;
    const std::size_t open = kw.find('[');
    if (open == std::string::npos) {
        id = kw.substr(2);
        return true;
    }
    id = kw.substr(2, open - 2);
    const std::string inside =
        kw.back() == ']' ? kw.substr(open + 1, kw.size() - open - 2) : std::string();
    bool ok = !inside.empty() && inside.size() < 10 && kind != 'v' && !id.empty();
    for (char c : inside) ok = ok && std::isdigit(static_cast<unsigned char>(c));
    if (!ok || std::atoi(inside.c_str()) <= 0)
        throw InputError("Invalid thermo keyword '" + kw +
                         "': the index in brackets must be a "
                         "positive integer, as c_ID[2]");
    index = std::atoi(inside.c_str());
    return true;
}

bool has_d(const std::string& fmt) {
    return fmt.find('d') != std::string::npos;
}

} // namespace

Thermo::Thermo() : keywords_(default_keywords) {}

std::string Thermo::column_name(const std::string& keyword) {
    static const std::map<std::string, std::string> names = {{"step", "Step"},
                                                             {"elapsed", "Elapsed"},
                                                             {"elaplong", "Elaplong"},
                                                             {"dt", "Dt"},
                                                             {"time", "Time"},
                                                             {"cpu", "CPU"},
                                                             {"tpcpu", "T/CPU"},
                                                             {"spcpu", "S/CPU"},
                                                             {"cpuremain", "CPULeft"},
                                                             {"part", "Part"},
                                                             {"atoms", "Atoms"},
                                                             {"ke", "KinEng"},
                                                             {"pe", "PotEng"},
                                                             {"etotal", "TotEng"},
                                                             {"temp", "Temp"},
                                                             {"press", "Press"},
                                                             {"vol", "Volume"},
                                                             {"area", "Area"},
                                                             {"lx", "Lx"},
                                                             {"ly", "Ly"},
                                                             {"xlo", "Xlo"},
                                                             {"xhi", "Xhi"},
                                                             {"ylo", "Ylo"},
                                                             {"yhi", "Yhi"},
                                                             {"nbuild", "Nbuild"},
                                                             {"ndanger", "Ndanger"},
                                                             {"grains", "Grains"},
                                                             {"contacts", "Contacts"}};
    auto it = names.find(keyword);
    if (it != names.end()) return it->second;
    char kind;
    std::string id;
    int index;
    try {
        if (split_reference(keyword, kind, id, index)) return keyword;
    } catch (const InputError&) {
        return keyword;
    }
    // keywords added by styles (wall forces, stresses...): capitalised, as LAMMPS's own
    std::string name = keyword;
    if (!name.empty())
        name[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(name[0])));
    return name;
}

bool Thermo::integer_keyword(const std::string& keyword) {
    return keyword == "step" || keyword == "elapsed" || keyword == "elaplong" ||
           keyword == "atoms" || keyword == "grains" || keyword == "part" || keyword == "nbuild" ||
           keyword == "ndanger" || keyword == "contacts";
}

void Thermo::set_style(const Args& args) {
    if (args.empty())
        throw InputError("Illegal thermo_style command: usage is thermo_style custom KEYWORD ... "
                         "or thermo_style one");
    if (args[0] == "one") {
        if (args.size() != 1)
            throw InputError("Illegal thermo_style command: 'one' takes no keywords");
        keywords_ = default_keywords;
    } else if (args[0] == "custom") {
        if (args.size() < 2)
            throw InputError("Illegal thermo_style command: 'custom' needs at least one keyword");
        std::vector<std::string> kws;
        for (std::size_t k = 1; k < args.size(); ++k) {
            char kind;
            std::string id;
            int index;
            split_reference(args[k], kind, id, index); // validates brackets
            kws.push_back(args[k]);
        }
        keywords_ = std::move(kws);
    } else if (args[0] == "multi" || args[0] == "yaml") {
        throw InputError("Thermo style '" + args[0] +
                         "' is not supported by Granula. Valid thermo styles are: custom one");
    } else {
        throw InputError("Unknown thermo style '" + args[0] +
                         "'. Valid thermo styles are: custom one");
    }
    // LAMMPS: a new thermo_style resets the thermo_modify formats
    line_format_.clear();
    int_format_.clear();
    float_format_.clear();
    column_format_.clear();
}

void Thermo::modify(const Args& args) {
    if (args.empty())
        throw InputError("Illegal thermo_modify command: usage is thermo_modify KEYWORD VALUE ...");
    for (std::size_t k = 0; k < args.size();) {
        const std::string& key = args[k];
        auto need = [&](std::size_t n) {
            if (k + n >= args.size())
                throw InputError("Illegal thermo_modify command: '" + key + "' needs " +
                                 std::to_string(n) + (n == 1 ? " value" : " values"));
        };
        if (key == "format") {
            if (k + 1 < args.size() && args[k + 1] == "none") {
                line_format_.clear();
                int_format_.clear();
                float_format_.clear();
                column_format_.clear();
                k += 2;
                continue;
            }
            need(2);
            const std::string& which = args[k + 1];
            const std::string& fmt = args[k + 2];
            if (which == "line") {
                std::vector<std::string> words = split_words_simple(fmt);
                for (const std::string& w : words)
                    check_user_format(w, "thermo_modify format line");
                line_format_ = fmt;
            } else if (which == "int") {
                if (!has_d(fmt))
                    throw InputError("Thermo_modify int format does not contain d character: '" +
                                     fmt + "'");
                check_user_format(fmt, "thermo_modify format int");
                int_format_ = fmt;
            } else if (which == "float") {
                check_user_format(fmt, "thermo_modify format float");
                float_format_ = fmt;
            } else {
                const long long n = parse_int(which, "thermo_modify format column (line, int, "
                                                     "float, none or a column number)");
                if (n < 1 || n > 1000)
                    throw InputError("Illegal thermo_modify format column " + which +
                                     ": columns are numbered from 1");
                check_user_format(fmt, "thermo_modify format " + which);
                if (column_format_.size() < static_cast<std::size_t>(n))
                    column_format_.resize(static_cast<std::size_t>(n));
                column_format_[static_cast<std::size_t>(n - 1)] = fmt;
            }
            k += 3;
        } else if (key == "flush") {
            need(1);
            flush = parse_bool(args[k + 1], "thermo_modify flush");
            k += 2;
        } else if (key == "norm") {
            need(1);
            norm = parse_bool(args[k + 1], "thermo_modify norm");
            k += 2;
        } else if (key == "lost" || key == "lost/bond" || key == "warn") {
            need(1);
            k += 2; // grains are never lost through the walls: accepted for LAMMPS decks
        } else {
            unknown_keyword(key, "thermo_modify command", "format flush norm lost lost/bond warn");
        }
    }
}

std::vector<std::string> Thermo::split_words_simple(const std::string& text) {
    std::vector<std::string> words;
    std::string w;
    for (char c : text) {
        if (std::isspace(static_cast<unsigned char>(c))) {
            if (!w.empty()) words.push_back(w);
            w.clear();
        } else
            w += c;
    }
    if (!w.empty()) words.push_back(w);
    return words;
}

std::string Thermo::format_for(std::size_t column) const {
    if (column < column_format_.size() && !column_format_[column].empty())
        return column_format_[column];
    const bool is_int = integer_keyword(keywords_[column]);
    if (is_int && !int_format_.empty()) return int_format_;
    if (!is_int && !float_format_.empty()) return float_format_;
    if (!line_format_.empty()) {
        std::vector<std::string> words = split_words_simple(line_format_);
        if (column < words.size()) return words[column];
    }
    return is_int ? "%8d" : "%12.8g";
}

double Thermo::value(Simulation& sim, const std::string& kw, bool normalize) {
    char kind;
    std::string id;
    int index;
    if (split_reference(kw, kind, id, index)) {
        if (kind == 'v') {
            if (!sim.evaluator || !sim.evaluator->has_variable(id))
                throw InputError("Variable name '" + id + "' for thermo keyword '" + kw +
                                 "' does not exist");
            return sim.evaluator->variable_value(id);
        }
        return sim.reference(kind, id, index);
    }
    std::optional<double> v = sim.keyword(kw);
    if (!v)
        throw InputError("Unknown thermo keyword '" + kw +
                         "'. Valid keywords include: step elapsed dt time cpu ke atoms, c_ID, "
                         "c_ID[i], f_ID, f_ID[i], v_name");
    if (normalize && kw == "ke" && sim.grains.count() > 0)
        return *v / static_cast<double>(sim.grains.count());
    return *v;
}

std::string Thermo::header_text() const {
    std::string text;
    for (const std::string& kw : keywords_) text += column_name(kw) + " ";
    return text;
}

std::string Thermo::line_text(Simulation& sim) {
    std::string text;
    for (std::size_t c = 0; c < keywords_.size(); ++c) {
        const double v = value(sim, keywords_[c], norm);
        const std::string fmt = format_for(c);
        if (integer_keyword(keywords_[c])) {
            const long long iv = std::isfinite(v) && std::fabs(v) < 9.2e18
                                     ? static_cast<long long>(std::llround(v))
                                     : 0;
            text += format_user_int(fmt, iv);
        } else {
            text += format_user(fmt, v);
        }
        text += ' ';
    }
    return text;
}

void Thermo::header(Simulation& sim) {
    // evaluate once so that an unknown keyword is reported before any output
    for (const std::string& kw : keywords_) value(sim, kw, norm);
    sim.out.both(header_text() + "\n");
}

void Thermo::line(Simulation& sim) {
    sim.out.both(line_text(sim) + "\n");
    last_step = sim.step;
    // Always, whatever thermo_modify flush says: a run killed in its first seconds leaves its
    // screen and log up to the last thermo line (one flush per line costs nothing measurable).
    sim.out.flush();
}

} // namespace granula
