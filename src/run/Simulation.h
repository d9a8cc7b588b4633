#pragma once
// Everything of one simulated scene: grains, shapes, walls, neighbours, contacts, the style
// instances, groups, thermo output, step and time. No globals: styles get the Simulation in their
// constructor. The interpreter owns the Simulation and recreates it on `clear`.
#include "api/Evaluator.h"
#include "api/Style.h"
#include "contact/ContactTable.h"
#include "grains/Grains.h"
#include "grains/Shapes.h"
#include "grains/Walls.h"
#include "neighbor/NeighborList.h"
#include "output/Output.h"
#include "output/Thermo.h"
#include "run/Groups.h"
#include "run/Progress.h"

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <vector>

namespace granula {

/// region ID block xlo xhi ylo yhi: an axis-aligned rectangle.
struct Region {
    double xlo = 0, xhi = 0, ylo = 0, yhi = 0;
    bool contains(Vec2 p) const { return p.x >= xlo && p.x <= xhi && p.y >= ylo && p.y <= yhi; }
};

class Simulation {
public:
    explicit Simulation(Output& output);
    ~Simulation();
    Simulation(const Simulation&) = delete;
    Simulation& operator=(const Simulation&) = delete;

    // --- the scene -----------------------------------------------------------------------------
    Grains grains;
    Shapes shapes;
    Box box;
    Groups groups;
    std::map<std::string, Region> regions;
    ContactTable contacts;
    NeighborList neighbors;

    // --- styles --------------------------------------------------------------------------------
    std::unique_ptr<Pair> pair;
    std::string pair_style;
    std::vector<std::unique_ptr<Fix>> fixes;
    std::vector<std::unique_ptr<Compute>> computes;
    std::vector<std::unique_ptr<Dump>> dumps;

    Fix* find_fix(const std::string& id) const;
    Compute* find_compute(const std::string& id) const;
    Dump* find_dump(const std::string& id) const;
    void add_fix(std::unique_ptr<Fix> fix); ///< replaces a fix with the same id (LAMMPS)
    void remove_fix(const std::string& id); ///< InputError when absent
    void add_compute(std::unique_ptr<Compute> compute);
    void remove_compute(const std::string& id);
    void add_dump(std::unique_ptr<Dump> dump);
    void remove_dump(const std::string& id);

    // --- time ----------------------------------------------------------------------------------
    double dt = 0.0;    ///< time step [s]; 0 until `timestep`
    long long step = 0; ///< current step number
    double time = 0.0;  ///< elapsed simulated time [s]
    /// Changes whenever the state may have changed (each step, each setup): compute caches key on
    /// it.
    long long serial = 0;
    long long run_first = 0, run_last = 0; ///< steps of the current run (for thermo/progress)
    /// Inside `run` (its setup included): ramp() and the other run functions may be evaluated.
    bool running = false;

    /// Runs n steps (`run N`); `upto` makes N the last step rather than a count.
    void run(long long n, bool pre = true, bool post = true);
    /// Set by a fix (halt) or a signal: the run ends after the current step.
    bool stop_requested = false;
    /// SIGINT/SIGTERM seen: writes a restart and the pending output, then raises RunError. The
    /// interpreter calls it between commands (`in_run` false: no thermo line) so that a deck
    /// looping without a run stops too.
    void stop_on_signal(int signal, bool in_run = true);

    // --- the contact table (ContactTable) ------------------------------------------------------
    /// Whether the pair style records the contact table on `step` of the current run: only when
    /// a compute or dump reads it (init) and something reads output after that step's forces:
    /// the run's first (setup) and last steps, thermo and contact-dump steps, periodic restarts,
    /// and fixes that evaluate variables then (Fix::reads_output_on). Elsewhere the table keeps
    /// the last recorded step, and a contact compute read on another step is an error
    /// (require_current), never a stale value.
    bool contacts_needed_on(long long step) const;
    /// Records the table on every step (benchmarks of its cost, checks of the schedule).
    bool record_contacts_every_step = false;

    // --- output and references -----------------------------------------------------------------
    Output& out;
    Thermo thermo;
    Evaluator* evaluator = nullptr; ///< set by the interpreter
    /// c_ID / c_ID[i] / f_ID / f_ID[i] for expressions and thermo (index 0 = scalar).
    double reference(char kind, const std::string& id, int index);
    /// A thermo keyword's value now (step, time, ke, ...), nullopt when unknown.
    std::optional<double> keyword(const std::string& name);

    // --- derived quantities used by several styles ---------------------------------------------
    double kinetic_energy() const; ///< translational + rotational [J/m]
    double min_grain_mass() const;
    /// Critical time step estimate sqrt(m_min / k_n) (0 when no pair style yet).
    double critical_timestep() const;

    std::mt19937_64 rng{12345}; ///< seeded by commands that draw random numbers

    /// Every style's init(): called before a run and when the deck asks for values between runs.
    void init();
    /// First forces of a run (the `setup` phase of LAMMPS).
    void setup();
    /// One time step of the run loop.
    void step_once();

    Progress progress;
    /// Steps between the cheap sanity checks (NaN, grains outside the walls, huge overlaps).
    int check_every = 1000;
    /// Raises RunError naming the step, the grain and the likely cause when the state is broken.
    void check_state();

    // --- restart files (src/restart) -----------------------------------------------------------
    /// `restart N file [file2]`: a checkpoint every N steps (0: none).
    struct RestartSchedule {
        long long every = 0;
        std::vector<std::string> files; ///< one name (`*` = step) or two that alternate
        std::size_t next = 0;           ///< which of two files comes next
        long long last_step = -1;       ///< the step last checkpointed
        /// A checkpoint is due on `step`.
        bool due(long long step) const { return every > 0 && !files.empty() && step % every == 0; }
    } restart_schedule;
    /// Set by read_restart: the next setup reuses the saved forces (bit-identical continuation)
    /// when the state still has this fingerprint, i.e. the deck changed nothing that moves grains.
    std::optional<std::uint32_t> resume_fingerprint;

private:
    void integrate_walls();
    void output_step();
    /// check_state(), and on failure a last restart file and dump for inspection.
    void check_state_or_save();
    std::vector<Fix*> hook_[6];
    bool needs_setup_ = true;
    bool contacts_wanted_ = false;         ///< some compute or dump reads the contact table (init)
    bool record_next_step_ = false;        ///< a signal stop waits for one recorded step
    double checked_kinetic_energy_ = -1.0; ///< at the previous check_state (energy growth)
};

} // namespace granula
