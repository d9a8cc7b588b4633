#pragma once
// pair_coeff for the contact pair styles (no atom types in Granula: the first two words say which
// contacts the law applies to):
//   pair_coeff * * kn 1e7 kt 1e7 mu 0.5 damping 0.1      grain-grain (and walls, unless set)
//   pair_coeff * wall kn 1e7 ktkn 1.0 mu 0.0             grain-wall only
// Keywords: kn, kt (or ktkn = kt/kn), mu, damping (fraction of critical damping zeta).
#include "contact/ContactLaw.h"
#include "core/Parse.h"

namespace granula {

struct PairCoefficients {
    ContactLaw grain;
    ContactLaw wall;
    bool grain_set = false, wall_set = false;
    bool kt_ratio_set = false;
    double kt_ratio = 1.0;

    /// Parses one pair_coeff line; extra keywords are handed to `extra` (word index, args) which
    /// returns how many words it consumed, 0 if it does not know the word.
    template <class Extra> void parse(const Args& args, const std::string& style, Extra&& extra);
    void parse(const Args& args, const std::string& style) {
        parse(args, style, [](std::size_t, const Args&) { return std::size_t{0}; });
    }
    /// Throws unless kn was given.
    void check(const std::string& style) const;
};

template <class Extra>
void PairCoefficients::parse(const Args& args, const std::string& style, Extra&& extra) {
    require_args(args, 2, "pair_coeff * * kn K [kt K | ktkn R] [mu M] [damping Z]");
    const bool all = args[0] == "*" && args[1] == "*";
    const bool walls = args[0] == "*" && args[1] == "wall";
    if (!all && !walls)
        throw InputError("Incorrect args for pair coefficients: '" + args[0] + " " + args[1] +
                         "' (pair_style " + style + " takes '* *' or '* wall')");
    // Start from what is already set, so `pair_coeff * * mu 0.5` changes only mu.
    ContactLaw law = walls ? (wall_set ? wall : grain) : grain;
    bool kt_given = false;
    for (std::size_t k = 2; k < args.size();) {
        const std::string& w = args[k];
        auto value = [&](const char* what) {
            if (k + 1 >= args.size()) throw InputError("Missing value after '" + w + "'");
            return parse_double(args[k + 1], what);
        };
        if (w == "kn")
            law.kn = value("kn");
        else if (w == "kt") {
            law.kt = value("kt");
            kt_given = true;
            kt_ratio_set = false;
        } else if (w == "ktkn") {
            kt_ratio = value("ktkn");
            kt_ratio_set = true;
            kt_given = true;
        } else if (w == "mu")
            law.mu = value("mu");
        else if (w == "damping")
            law.zeta = value("damping");
        else {
            const std::size_t used = extra(k, args);
            if (used == 0)
                unknown_keyword(w, "pair_coeff for pair_style " + style, "kn kt ktkn mu damping");
            k += used;
            continue;
        }
        k += 2;
    }
    if (kt_ratio_set)
        law.kt = kt_ratio * law.kn;
    else if (!kt_given && law.kt == 0.0)
        law.kt = law.kn; // the study's k_t = k_n
    if (law.kn < 0 || law.kt < 0 || law.mu < 0 || law.zeta < 0)
        throw InputError("pair_coeff values must be non-negative");
    if (walls) {
        wall = law;
        wall_set = true;
    } else {
        grain = law;
        grain_set = true;
        if (!wall_set) wall = law;
    }
}

inline void PairCoefficients::check(const std::string& style) const {
    if (!grain_set || grain.kn <= 0)
        throw InputError("All pair coeffs are not set: pair_style " + style +
                         " needs 'pair_coeff * * kn K ...'");
}

} // namespace granula
