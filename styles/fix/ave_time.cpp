// fix ID group ave/time Nevery Nrepeat Nfreq value1 value2 ... keyword args ...
//   value = c_ID | c_ID[i] | c_ID[*] | f_ID | f_ID[i] | f_ID[*] | v_name
//   keyword = mode scalar|vector, ave one|running|window M, start N, file name,
//             title1 text, title2 text, title3 text
//
// LAMMPS's time averaging (its doc page fix_ave_time, same semantics and same file format):
// every Nfreq steps the fix outputs the mean of Nrepeat samples taken Nevery steps apart, the
// last one on the output step itself (steps Nfreq - (Nrepeat-1) Nevery, ..., Nfreq). `ave one`
// outputs that mean, `ave running` the mean of every output so far, `ave window M` the mean of
// the last M outputs. `mode vector` averages whole vectors (c_ID / f_ID of equal length)
// element by element, one row per element. The group is ignored.
//
// File (`file`): LAMMPS's format, written line by line and flushed after each output:
//   # Time-averaged data for fix ID            (title1)
//   # TimeStep v_a c_b[2]                      (title2; mode vector: "# TimeStep Number-of-rows")
//   1000 1.2345 6.789                          (mode vector: "1000 N" then "i v1 v2 ..." rows,
//                                               title3 "# Row c_a c_b")
// numbers in printf's %g. f_ID gives the last output: a scalar when mode scalar has one value,
// f_ID[i] the i-th value otherwise (mode vector with one value: row i); 0 before the first
// output, as in LAMMPS.
// Cost: the values' own cost on each sample step; nothing on the other steps.
#include "api/Style.h"
#include "output/AtomicFile.h"
#include "run/Simulation.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <deque>
#include <memory>

namespace granula {

namespace {
struct FileCloser {
    void operator()(std::FILE* f) const {
        if (f) std::fclose(f);
    }
};
} // namespace

class AveTimeFix : public Fix {
public:
    AveTimeFix(Simulation& sim, const std::string& id, const std::string& group, const Args& args)
        : Fix(sim, id, group) {
        const std::string usage =
            "fix ID group ave/time Nevery Nrepeat Nfreq value ... keyword ...";
        require_args(args, 4, usage);
        nevery_ = parse_int(args[0], "fix ave/time Nevery");
        nrepeat_ = parse_int(args[1], "fix ave/time Nrepeat");
        nfreq_ = parse_int(args[2], "fix ave/time Nfreq");
        if (nevery_ <= 0 || nrepeat_ <= 0 || nfreq_ <= 0)
            throw InputError("Illegal fix ave/time command: Nevery, Nrepeat and Nfreq must be > 0");
        if (nfreq_ % nevery_ != 0 || nrepeat_ * nevery_ > nfreq_)
            throw InputError("Illegal fix ave/time command: Nfreq must be a multiple of Nevery "
                             "and Nrepeat * Nevery must not exceed Nfreq");
        std::size_t k = 3;
        std::vector<std::string> words;
        for (; k < args.size(); ++k) {
            const std::string& w = args[k];
            if (w.size() < 3 || w[1] != '_' || (w[0] != 'c' && w[0] != 'f' && w[0] != 'v')) break;
            words.push_back(w);
        }
        if (words.empty())
            throw InputError("Illegal fix ave/time command: no values (" + usage + ")");
        std::string file;
        for (; k < args.size(); ++k) {
            const std::string& w = args[k];
            auto value = [&]() -> const std::string& {
                if (k + 1 >= args.size())
                    throw InputError("fix ave/time: missing value after '" + w + "'");
                return args[++k];
            };
            if (w == "mode") {
                const std::string& v = value();
                if (v != "scalar" && v != "vector")
                    throw InputError("fix ave/time: unknown mode '" + v +
                                     "'. Valid choices are: scalar vector");
                vector_mode_ = v == "vector";
            } else if (w == "ave") {
                const std::string& v = value();
                if (v == "one")
                    ave_ = Ave::one;
                else if (v == "running")
                    ave_ = Ave::running;
                else if (v == "window") {
                    ave_ = Ave::window;
                    window_ = parse_int(value(), "fix ave/time ave window M");
                    if (window_ <= 0) throw InputError("fix ave/time: ave window M must be > 0");
                } else
                    throw InputError("fix ave/time: unknown ave '" + v +
                                     "'. Valid choices are: one running window");
            } else if (w == "start") {
                start_ = parse_int(value(), "fix ave/time start");
            } else if (w == "file") {
                file = value();
            } else if (w == "title1") {
                title_[0] = value();
            } else if (w == "title2") {
                title_[1] = value();
            } else if (w == "title3") {
                title_[2] = value();
            } else {
                unknown_keyword(w, "fix ave/time",
                                "c_ID f_ID v_name mode ave start file title1 title2 title3");
            }
        }
        for (const auto& w : words) add_value(w);
        if (vector_mode_)
            for (const Value& v : values_)
                if (v.kind == 'v' || v.index != 0)
                    throw InputError("fix ave/time mode vector: '" + v.name +
                                     "' is not a whole vector (use c_ID or f_ID)");
        nevery = static_cast<int>(nevery_);
        nvalid_ = next_valid();
        if (!file.empty()) open(file);
    }

    unsigned hooks() const override { return END_OF_STEP; }

    void init() override {
        for (Value& v : values_) resolve(v);
        if (vector_mode_) {
            rows_ = 0;
            for (std::size_t k = 0; k < values_.size(); ++k) {
                const std::size_t n = length(values_[k]);
                if (k == 0) rows_ = n;
                if (n != rows_)
                    throw InputError("fix ave/time mode vector: '" + values_[k].name + "' has " +
                                     std::to_string(n) + " elements, '" + values_[0].name +
                                     "' has " + std::to_string(rows_));
            }
        } else {
            rows_ = 1;
        }
        const std::size_t size = rows_ * values_.size();
        if (sum_.size() != size) {
            sum_.assign(size, 0.0);
            total_.assign(size, 0.0);
            out_.assign(size, 0.0);
            history_.clear();
        }
        // A run starting past the next sample (steps without this fix): LAMMPS resets.
        if (nvalid_ < sim_.step) {
            irepeat_ = 0;
            nvalid_ = next_valid();
        }
    }
    void setup() override { end_of_step(); }
    // Samples (variables, computes) on step nvalid_ only; it is past the current step whenever
    // the next step's forces are computed.
    bool reads_output_on(long long step) const override { return step == nvalid_; }

    void end_of_step() override {
        const long long step = sim_.step;
        if (step != nvalid_) return;
        if (irepeat_ == 0) std::fill(sum_.begin(), sum_.end(), 0.0);
        sample();
        if (++irepeat_ < nrepeat_) {
            nvalid_ += nevery_;
            return;
        }
        irepeat_ = 0;
        nvalid_ = step + nfreq_ - (nrepeat_ - 1) * nevery_;
        for (double& s : sum_) s /= static_cast<double>(nrepeat_);
        switch (ave_) {
        case Ave::one:
            out_ = sum_;
            break;
        case Ave::running:
            for (std::size_t k = 0; k < sum_.size(); ++k) total_[k] += sum_[k];
            ++outputs_;
            for (std::size_t k = 0; k < sum_.size(); ++k)
                out_[k] = total_[k] / static_cast<double>(outputs_);
            break;
        case Ave::window:
            history_.push_back(sum_);
            if (static_cast<long long>(history_.size()) > window_) history_.pop_front();
            std::fill(out_.begin(), out_.end(), 0.0);
            for (const auto& h : history_)
                for (std::size_t k = 0; k < h.size(); ++k) out_[k] += h[k];
            for (double& o : out_) o /= static_cast<double>(history_.size());
            break;
        }
        have_output_ = true;
        write_line(step);
    }

    std::optional<double> scalar() override {
        if (vector_mode_ || values_.size() != 1) return std::nullopt;
        return have_output_ ? out_[0] : 0.0;
    }
    std::size_t vector_size() const override {
        if (!vector_mode_) return values_.size() > 1 ? values_.size() : 0;
        return values_.size() == 1 ? rows_ : 0;
    }
    double vector(std::size_t i) override {
        return have_output_ && i < out_.size() ? out_[i] : 0.0;
    }

private:
    enum class Ave { one, running, window };
    struct Value {
        std::string name; ///< as written (after [*] expansion), for the file header
        char kind = 'c';
        std::string id;
        int index = 0; ///< 0: the scalar (or the whole vector in mode vector)
        Compute* compute = nullptr;
        Fix* fix = nullptr;
    };

    void add_value(const std::string& word) {
        Value v;
        v.name = word;
        v.kind = word[0];
        std::string rest = word.substr(2);
        const auto open_bracket = rest.find('[');
        if (open_bracket != std::string::npos) {
            if (rest.back() != ']' || v.kind == 'v')
                throw InputError("fix ave/time: bad value '" + word + "'");
            const std::string inside =
                rest.substr(open_bracket + 1, rest.size() - open_bracket - 2);
            rest = rest.substr(0, open_bracket);
            if (inside == "*") {
                v.id = rest;
                resolve(v);
                const std::size_t n =
                    v.kind == 'c' ? v.compute->vector_size() : v.fix->vector_size();
                if (n == 0)
                    throw InputError("fix ave/time: '" + word + "' has no vector to expand");
                for (std::size_t k = 1; k <= n; ++k)
                    add_value(word.substr(0, 2) + rest + "[" + std::to_string(k) + "]");
                return;
            }
            v.index = static_cast<int>(parse_int(inside, "fix ave/time index of " + word));
            if (v.index < 1) throw InputError("fix ave/time: index of '" + word + "' must be >= 1");
        }
        if (rest.empty()) throw InputError("fix ave/time: bad value '" + word + "'");
        v.id = rest;
        resolve(v);
        values_.push_back(v);
    }

    /// Finds the compute / fix of a value now, and checks it gives what the value asks for.
    void resolve(Value& v) {
        if (v.kind == 'c') {
            v.compute = sim_.find_compute(v.id);
            if (!v.compute)
                throw InputError("Compute ID '" + v.id + "' for fix ave/time does not exist");
            if (v.index == 0 && !vector_mode_ && !v.compute->has_scalar())
                throw InputError("Fix ave/time compute '" + v.id + "' does not calculate a scalar");
            if (v.index > 0 && static_cast<std::size_t>(v.index) > v.compute->vector_size())
                throw InputError("Fix ave/time compute '" + v.id +
                                 "' vector is accessed out of range");
        } else if (v.kind == 'f') {
            v.fix = sim_.find_fix(v.id);
            if (!v.fix) throw InputError("Fix ID '" + v.id + "' for fix ave/time does not exist");
            if (v.fix == this) throw InputError("fix ave/time '" + id_ + "' cannot average itself");
            if (v.index > 0 && static_cast<std::size_t>(v.index) > v.fix->vector_size())
                throw InputError("Fix ave/time fix '" + v.id + "' vector is accessed out of range");
        } else if (sim_.evaluator && !sim_.evaluator->has_variable(v.id)) {
            throw InputError("Variable name '" + v.id + "' for fix ave/time does not exist");
        }
    }

    std::size_t length(const Value& v) const {
        return v.kind == 'c' ? v.compute->vector_size() : v.fix->vector_size();
    }

    double value_now(const Value& v) {
        switch (v.kind) {
        case 'c':
            return v.index == 0 ? v.compute->scalar() : v.compute->vector(v.index);
        case 'f':
            if (v.index == 0) {
                auto s = v.fix->scalar();
                if (!s) throw InputError("Fix '" + v.id + "' does not compute a scalar");
                return *s;
            }
            return v.fix->vector(static_cast<std::size_t>(v.index - 1));
        default:
            if (!sim_.evaluator)
                throw InputError("fix ave/time: no variables to evaluate '" + v.name + "'");
            return sim_.evaluator->variable_value(v.id);
        }
    }

    void sample() {
        const std::size_t nv = values_.size();
        errno = 0;
        if (!vector_mode_) {
            for (std::size_t k = 0; k < nv; ++k) sum_[k] += value_now(values_[k]);
            return;
        }
        for (std::size_t k = 0; k < nv; ++k) {
            const Value& v = values_[k];
            if (length(v) != rows_)
                throw RunError("fix ave/time: the length of '" + v.name +
                               "' changed during the run");
            if (v.kind == 'c') {
                const auto& vec = v.compute->vector_values();
                for (std::size_t r = 0; r < rows_; ++r) sum_[r * nv + k] += vec[r];
            } else {
                for (std::size_t r = 0; r < rows_; ++r) sum_[r * nv + k] += v.fix->vector(r);
            }
        }
    }

    /// LAMMPS's FixAveTime::nextvalid(): the first sample step of the next output at or after now.
    long long next_valid() const {
        const long long step = sim_.step;
        long long n = (step / nfreq_) * nfreq_ + nfreq_;
        while (n < start_) n += nfreq_;
        if (n - nfreq_ == step && nrepeat_ == 1)
            n = step;
        else
            n -= (nrepeat_ - 1) * nevery_;
        if (n < step) n += nfreq_;
        return n;
    }

    void open(const std::string& name) {
        if (const std::string error = make_parent_directories(name); !error.empty())
            throw InputError("Cannot open fix ave/time file '" + name + "': " + error);
        file_.reset(std::fopen(name.c_str(), "w"));
        if (!file_)
            throw InputError("Cannot open fix ave/time file '" + name +
                             "' for writing: " + std::strerror(errno));
        file_name_ = name;
        std::FILE* f = file_.get();
        errno = 0;
        std::fprintf(f, "%s\n",
                     title_[0].empty() ? ("# Time-averaged data for fix " + id_).c_str()
                                       : title_[0].c_str());
        std::string names;
        for (const Value& v : values_) names += " " + v.name;
        if (!vector_mode_) {
            std::fprintf(f, "%s\n",
                         title_[1].empty() ? ("# TimeStep" + names).c_str() : title_[1].c_str());
        } else {
            std::fprintf(f, "%s\n",
                         title_[1].empty() ? "# TimeStep Number-of-rows" : title_[1].c_str());
            std::fprintf(f, "%s\n",
                         title_[2].empty() ? ("# Row" + names).c_str() : title_[2].c_str());
        }
        check_written(f);
    }

    /// After the text of one output: a full disk stops the run, naming the file and the reason.
    void check_written(std::FILE* f) {
        if (std::fflush(f) == 0 && !std::ferror(f)) return;
        const int error = errno;
        file_.reset(); // closed: the lines before stay, no half line follows them
        throw RunError("fix ave/time '" + id_ + "': cannot write file '" + file_name_ +
                       "': " + (error != 0 ? std::strerror(error) : "input/output error"));
    }

    void write_line(long long step) {
        std::FILE* f = file_.get();
        if (!f) return;
        const std::size_t nv = values_.size();
        errno = 0;
        if (!vector_mode_) {
            std::fprintf(f, "%lld", step);
            for (std::size_t k = 0; k < nv; ++k) std::fprintf(f, " %g", out_[k]);
            std::fprintf(f, "\n");
        } else {
            std::fprintf(f, "%lld %zu\n", step, rows_);
            for (std::size_t r = 0; r < rows_; ++r) {
                std::fprintf(f, "%zu", r + 1);
                for (std::size_t k = 0; k < nv; ++k) std::fprintf(f, " %g", out_[r * nv + k]);
                std::fprintf(f, "\n");
            }
        }
        check_written(f);
    }

    long long nevery_ = 1, nrepeat_ = 1, nfreq_ = 1, start_ = 0, window_ = 0;
    bool vector_mode_ = false;
    Ave ave_ = Ave::one;
    std::string title_[3];
    std::vector<Value> values_;
    std::size_t rows_ = 1;
    long long nvalid_ = 0, irepeat_ = 0, outputs_ = 0;
    std::vector<double> sum_, total_, out_;
    std::deque<std::vector<double>> history_;
    bool have_output_ = false;
    std::unique_ptr<std::FILE, FileCloser> file_;
    std::string file_name_;
};

} // namespace granula

GRANULA_FIX("ave/time", granula::AveTimeFix);
