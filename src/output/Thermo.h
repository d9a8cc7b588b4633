#pragma once
// Thermodynamic output in LAMMPS's layout (thermo, thermo_style custom, thermo_modify), so that
// LAMMPS users' log parsers read Granula logs unchanged: a header line of column names, one line
// of values per output step ("%8d" integers, "%12.8g" reals, each followed by a space), and a
// "Loop time of ..." line closing each run (written by the run loop).
//
//   thermo N                         a line every N steps (0: first and last step of a run)
//   thermo_style custom kw kw ...    step elapsed dt time cpu ke atoms, c_ID c_ID[i] f_ID f_ID[i]
//                                    v_name, and any keyword Simulation::keyword() knows
//   thermo_style one                 step time ke (the default)
//   thermo_modify format line "..." | format int F | format float F | format N F | format none
//                 flush yes/no | norm yes/no
#include "core/Parse.h"

#include <string>
#include <vector>

namespace granula {

class Simulation;

class Thermo {
public:
    Thermo();
    int every = 0; ///< 0: only the first and last step of a run
    /// A line is due on `step` by the interval (the run's first and last lines come anyway).
    bool due(long long step) const { return every > 0 && step % every == 0; }
    /// thermo_style custom kw kw ... (also "one" as LAMMPS's preset)
    void set_style(const Args& args);
    /// thermo_modify keyword value ... (format, norm, flush)
    void modify(const Args& args);
    const std::vector<std::string>& keywords() const { return keywords_; }

    /// Checks every keyword against the simulation and writes the column names.
    void header(Simulation& sim);
    /// One line of values for the current step.
    void line(Simulation& sim);
    /// The text of the header and of a line, without writing them (for tests and the run loop).
    std::string header_text() const;
    std::string line_text(Simulation& sim);

    /// The column name LAMMPS prints for a keyword (ke -> KinEng, step -> Step, c_x stays).
    static std::string column_name(const std::string& keyword);
    /// Keywords whose value is an integer (printed with the integer format).
    static bool integer_keyword(const std::string& keyword);
    /// Value of one keyword now (c_, f_, v_ or a Simulation keyword); InputError when unknown.
    static double value(Simulation& sim, const std::string& keyword, bool normalize);

    bool flush = false;
    bool norm = false;        ///< thermo_modify norm yes: extensive values divided by grains
    long long last_step = -1; ///< the step of the last thermo line written

private:
    std::string format_for(std::size_t column) const;
    static std::vector<std::string> split_words_simple(const std::string& text);
    std::vector<std::string> keywords_;
    std::string line_format_;                ///< thermo_modify format line (words per column)
    std::string int_format_, float_format_;  ///< thermo_modify format int / float
    std::vector<std::string> column_format_; ///< per-column override (thermo_modify format N)
};

} // namespace granula
