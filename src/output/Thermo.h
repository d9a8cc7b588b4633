#pragma once
// Thermodynamic output in LAMMPS's layout (thermo, thermo_style custom, thermo_modify), so that
// LAMMPS users' log parsers read Granula logs unchanged: a header line of column names, one line
// of values per output step ("%8d" integers, "%12.8g" reals, each followed by a space), and a
// "Loop time of ..." line closing each run.
#include "core/Parse.h"

#include <string>
#include <vector>

namespace granula {

class Simulation;

class Thermo {
public:
    Thermo();
    int every = 0; ///< 0: only the first and last step of a run
    /// thermo_style custom kw kw ... (also "one"/"multi" as LAMMPS's presets)
    void set_style(const Args& args);
    /// thermo_modify keyword value ... (format, norm, flush, lost)
    void modify(const Args& args);
    const std::vector<std::string>& keywords() const { return keywords_; }

    void header(Simulation& sim);
    void line(Simulation& sim);
    /// The column name LAMMPS prints for a keyword (ke -> KinEng, step -> Step, c_x stays).
    static std::string column_name(const std::string& keyword);
    /// Keywords whose value is an integer (printed with the integer format).
    static bool integer_keyword(const std::string& keyword);
    bool flush = false;
    long long last_step = -1; ///< the step of the last thermo line written

private:
    std::vector<std::string> keywords_;
    std::string int_format_ = "{:8d}", float_format_ = "%12.8g";
    std::vector<std::string> column_format_; ///< per-column override (thermo_modify format N)
};

} // namespace granula
