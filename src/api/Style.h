#pragma once
// Base classes of the four style families and their registries. A style's .cpp registers itself:
//   GRANULA_PAIR("clump", ClumpPair)
//   GRANULA_FIX("servo/wall", ServoWallFix)
//   GRANULA_COMPUTE("compacity", CompacityCompute)
//   GRANULA_DUMP("vtk", VtkDump)
// and the run loop calls only the few hooks each one declares.
#include "core/Parse.h"
#include "core/Registry.h"

#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace granula {

class Simulation;
class BinaryWriter;
class BinaryReader;

// ---------------------------------------------------------------------------------------------
/// A pair style finds the contact points between grains (and between grains and walls) and adds
/// the contact forces. Dispatch is once per step, never per contact.
class Pair {
public:
    explicit Pair(Simulation& sim) : sim_(sim) {}
    virtual ~Pair() = default;
    /// pair_coeff * * keyword value ...
    virtual void coeff(const Args& args) = 0;
    /// Before each run: check that the coefficients are complete, size the buffers.
    virtual void init() {}
    /// Adds contact forces and torques to grains and walls; records points when asked.
    virtual void compute() = 0;
    /// Normal stiffness (for the critical time step and the servo gains).
    virtual double normal_stiffness() const = 0;
    /// Drops every tangential spring (e.g. after the deck changed the grains by hand).
    virtual void reset_history() {}
    /// Largest overlap seen in the last compute, relative to the smallest grain size (failure
    /// check).
    virtual double max_relative_overlap() const { return 0.0; }
    virtual void write_state(BinaryWriter&) const {}
    virtual void read_state(BinaryReader&) {}

    /// How the style was made (set by GRANULA_PAIR) and every pair_coeff line since: a restart
    /// file recreates the pair from them (src/restart).
    std::string style_name;
    Args style_args;
    std::vector<Args> coeff_lines;

protected:
    Simulation& sim_;
};

// ---------------------------------------------------------------------------------------------
/// The points in a step where a fix may act (LAMMPS's fix mask, trimmed to what 2D DEM needs).
enum FixHook : unsigned {
    INITIAL_INTEGRATE = 1u << 0, ///< first half of the time step: move grains
    POST_INTEGRATE = 1u << 1,    ///< after the grains moved, before neighbours/forces
    PRE_FORCE = 1u << 2,         ///< forces zeroed, before the pair style
    POST_FORCE = 1u << 3,        ///< after all contact forces: add fields, damping
    FINAL_INTEGRATE = 1u << 4,   ///< second half of the time step: update velocities
    END_OF_STEP = 1u << 5,       ///< after the step is complete, every `nevery` steps
};

/// A run-ending condition as a fix checks it (fix halt), for the run's progress line: the value
/// of its last check, and with an ordering operator (< <= > >=) the distance to the target.
struct HaltReport {
    std::string name;     ///< the attribute as written, without a `v_` prefix
    std::string op;       ///< "<", ">=", "==", ...
    double target = 0.0;  ///< the value the attribute is compared with
    bool ordered = false; ///< < <= > >=: the value approaches the target
    long long step = -1;  ///< step of the last check; -1 before the first one of this run
    double value = 0.0;   ///< the attribute at that check
    double start = 0.0;   ///< the attribute at the first check of this run
};

class Fix {
public:
    Fix(Simulation& sim, std::string id, std::string group)
        : sim_(sim), id_(std::move(id)), group_(std::move(group)) {}
    virtual ~Fix() = default;

    virtual unsigned hooks() const = 0;
    /// Before each run (after the deck's changes): resolve variables, compute ids, sizes.
    virtual void init() {}
    /// At the start of a run, after the first forces were computed.
    virtual void setup() {}
    virtual void initial_integrate() {}
    virtual void post_integrate() {}
    virtual void pre_force() {}
    virtual void post_force() {}
    virtual void final_integrate() {}
    virtual void end_of_step() {}
    /// fix_modify ID keyword value ...
    virtual void modify(const Args& args);

    /// This fix integrates the grains' equations of motion (at most one per grain).
    virtual bool integrates() const { return false; }
    /// After the forces of `step` this fix evaluates variables or computes, or may end the run
    /// (so that a thermo line follows): the pair style then records that step's contact table,
    /// which it otherwise writes only on the steps that output reads (Simulation::
    /// contacts_needed_on). Asked before the step's forces; the default: never.
    virtual bool reads_output_on(long long /*step*/) const { return false; }
    /// Output for thermo, variables and fix ave/time: f_ID and f_ID[i] (1-based).
    virtual std::optional<double> scalar() { return std::nullopt; }
    virtual std::size_t vector_size() const { return 0; }
    virtual double vector(std::size_t /*i*/) { return 0.0; }
    /// Asks the run loop to end the current run after this step (fix halt, expand when done).
    bool halt_requested() const { return halt_; }
    /// Why, in a few words for the end-of-run line ("" when the fix gave none).
    const std::string& halt_reason() const { return halt_reason_; }
    void clear_halt() {
        halt_ = false;
        halt_reason_.clear();
    }
    /// The condition this fix ends runs on, updated at each of its checks (nullptr: none). Read
    /// by the progress line, which never evaluates the attribute itself.
    virtual const HaltReport* halt_report() const { return nullptr; }

    virtual void write_state(BinaryWriter&) const {}
    virtual void read_state(BinaryReader&) {}

    const std::string& id() const { return id_; }
    const std::string& group() const { return group_; }
    int nevery = 1; ///< end_of_step runs on steps divisible by nevery
    /// How the fix was made (set by GRANULA_FIX): a restart file recreates it from them.
    std::string style_name;
    Args style_args;

protected:
    void request_halt(std::string reason = {}) {
        halt_ = true;
        halt_reason_ = std::move(reason);
    }
    Simulation& sim_;
    std::string id_, group_;

private:
    bool halt_ = false;
    std::string halt_reason_;
};

// ---------------------------------------------------------------------------------------------
/// A compute turns the state into numbers: a scalar (c_ID), a vector (c_ID[i], 1-based), or
/// per-grain / per-contact data read by dumps. Results are cached for the step they were made in.
class Compute {
public:
    Compute(Simulation& sim, std::string id, std::string group)
        : sim_(sim), id_(std::move(id)), group_(std::move(group)) {}
    virtual ~Compute() = default;

    virtual void init() {}
    /// This compute reads the contact table (so the pair style must record it).
    virtual bool needs_contacts() const { return false; }
    virtual bool has_scalar() const { return false; }
    virtual std::size_t vector_size() const { return 0; }
    /// Cached per step: calls compute_scalar()/compute_vector() once per step.
    double scalar();
    double vector(std::size_t i); ///< 1-based, as in c_ID[i]
    const std::vector<double>& vector_values();
    virtual void modify(const Args& args);

    virtual void write_state(BinaryWriter&) const {}
    virtual void read_state(BinaryReader&) {}

    const std::string& id() const { return id_; }
    const std::string& group() const { return group_; }
    /// How the compute was made (set by GRANULA_COMPUTE): a restart file recreates it from them.
    std::string style_name;
    Args style_args;

protected:
    virtual double compute_scalar() { return 0.0; }
    virtual void compute_vector(std::vector<double>& /*out*/) {}
    Simulation& sim_;
    std::string id_, group_;

private:
    long long scalar_step_ = -1, vector_step_ = -1;
    double scalar_ = 0.0;
    std::vector<double> vector_;
};

// ---------------------------------------------------------------------------------------------
class Dump {
public:
    Dump(Simulation& sim, std::string id, std::string group)
        : sim_(sim), id_(std::move(id)), group_(std::move(group)) {}
    virtual ~Dump() = default;
    virtual void init() {}
    virtual bool needs_contacts() const { return false; }
    /// Writes one snapshot of the current step.
    virtual void write() = 0;
    /// Waits for output still being written in the background and throws its error; the run
    /// calls it at its end, on a stop and before saving a failed state.
    virtual void finish() {}
    /// dump_modify ID keyword value ...
    virtual void modify(const Args& args);
    const std::string& id() const { return id_; }
    int every = 1;
    long long last_written = -1;
    /// A snapshot is due on `step` (a multiple of every).
    bool due(long long step) const { return every > 0 && step % every == 0; }

protected:
    Simulation& sim_;
    std::string id_, group_;
};

// ---------------------------------------------------------------------------------------------
// Factories take the simulation, the id, the group and the style's own arguments.
using PairFactory = std::unique_ptr<Pair> (*)(Simulation&, const Args&);
using FixFactory = std::unique_ptr<Fix> (*)(Simulation&, const std::string&, const std::string&,
                                            const Args&);
using ComputeFactory = std::unique_ptr<Compute> (*)(Simulation&, const std::string&,
                                                    const std::string&, const Args&);
using DumpFactory = std::unique_ptr<Dump> (*)(Simulation&, const std::string&, const std::string&,
                                              const Args&);
using PairRegistry = Registry<PairFactory>;
using FixRegistry = Registry<FixFactory>;
using ComputeRegistry = Registry<ComputeFactory>;
using DumpRegistry = Registry<DumpFactory>;

} // namespace granula

#define GRANULA_PAIR(name, Type)                                                                   \
    static const bool GRANULA_CONCAT(granula_pair_registered_, __LINE__) =                         \
        ::granula::PairRegistry::instance().add(                                                   \
            name,                                                                                  \
            [](::granula::Simulation& s,                                                           \
               const ::granula::Args& a) -> std::unique_ptr<::granula::Pair> {                     \
                auto style = std::make_unique<Type>(s, a);                                         \
                style->style_name = name;                                                          \
                style->style_args = a;                                                             \
                return style;                                                                      \
            },                                                                                     \
            __FILE__)

#define GRANULA_STYLE_(Reg, Base, name, Type)                                                      \
    static const bool GRANULA_CONCAT(granula_style_registered_, __LINE__) =                        \
        ::granula::Reg::instance().add(                                                            \
            name,                                                                                  \
            [](::granula::Simulation& s, const std::string& id, const std::string& group,          \
               const ::granula::Args& a) -> std::unique_ptr<::granula::Base> {                     \
                return std::make_unique<Type>(s, id, group, a);                                    \
            },                                                                                     \
            __FILE__)
// Fixes and computes also remember their style and arguments (restart files recreate them).
#define GRANULA_NAMED_STYLE_(Reg, Base, name, Type)                                                \
    static const bool GRANULA_CONCAT(granula_style_registered_, __LINE__) =                        \
        ::granula::Reg::instance().add(                                                            \
            name,                                                                                  \
            [](::granula::Simulation& s, const std::string& id, const std::string& group,          \
               const ::granula::Args& a) -> std::unique_ptr<::granula::Base> {                     \
                auto style = std::make_unique<Type>(s, id, group, a);                              \
                style->style_name = name;                                                          \
                style->style_args = a;                                                             \
                return style;                                                                      \
            },                                                                                     \
            __FILE__)

#define GRANULA_FIX(name, Type) GRANULA_NAMED_STYLE_(FixRegistry, Fix, name, Type)
#define GRANULA_COMPUTE(name, Type) GRANULA_NAMED_STYLE_(ComputeRegistry, Compute, name, Type)
#define GRANULA_DUMP(name, Type) GRANULA_STYLE_(DumpRegistry, Dump, name, Type)
