#include "run/Simulation.h"

#include "core/Error.h"
#include "grains/FiniteState.h"
#include "restart/Restart.h"
#include "restart/Signals.h"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>

namespace granula {

Simulation::Simulation(Output& output) : out(output) {}
Simulation::~Simulation() = default;

namespace {
template <class T>
T* find_by_id(const std::vector<std::unique_ptr<T>>& list, const std::string& id) {
    for (const auto& item : list)
        if (item->id() == id) return item.get();
    return nullptr;
}
template <class T>
void remove_by_id(std::vector<std::unique_ptr<T>>& list, const std::string& id, const char* kind) {
    auto it = std::find_if(list.begin(), list.end(), [&](const auto& p) { return p->id() == id; });
    if (it == list.end())
        throw InputError(std::string("Could not find ") + kind + " ID '" + id + "'");
    list.erase(it);
}

/// Overlaps deeper than this fraction of the smaller grain's bounding radius are reported at a
/// run's setup: a sound packing never reaches them (the study's, at kappa 1000, overlap ~0.1%).
constexpr double start_overlap_limit = 0.05;

/// Reads the contact points of the setup's force computation: the pairs of grains, and the grains
/// against a wall, whose deepest point exceeds start_overlap_limit. One warning for each kind.
void warn_start_overlaps(const Simulation& sim) {
    const Grains& g = sim.grains;
    auto bound = [&](int i) { return g.size[i] * sim.shapes[g.shape[i]].bounding_radius; };
    struct Worst {
        std::vector<std::pair<int, int>> deep; // the pairs (i, j) with a deep point
        double relative = 0.0, overlap = 0.0;
        int i = -1, j = -1;
    } grains, walls;
    for (const ContactPoint& c : sim.contacts.points) {
        const double r = c.with_wall() ? bound(c.i) : std::min(bound(c.i), bound(c.j));
        if (!(r > 0) || c.overlap <= start_overlap_limit * r) continue;
        Worst& w = c.with_wall() ? walls : grains;
        w.deep.emplace_back(std::min(c.i, c.j), std::max(c.i, c.j));
        if (c.overlap / r > w.relative) {
            w.relative = c.overlap / r;
            w.overlap = c.overlap;
            w.i = c.i;
            w.j = c.j;
        }
    }
    for (Worst* w : {&grains, &walls}) {
        if (w->deep.empty()) continue;
        std::sort(w->deep.begin(), w->deep.end());
        const auto pairs = std::unique(w->deep.begin(), w->deep.end()) - w->deep.begin();
        static constexpr const char* side[4] = {"xlo", "xhi", "ylo", "yhi"};
        const std::string what = w == &grains ? fmt::format("{} pairs of grains overlap", pairs)
                                              : fmt::format("{} grains overlap a wall", pairs);
        const std::string worst =
            w == &grains ? fmt::format("grains {} and {}", g.tag[w->i], g.tag[w->j])
                         : fmt::format("grain {} and wall {}", g.tag[w->i], side[-1 - w->j]);
        sim.out.warning(fmt::format(
            "Step {}: {} by more than {:g}% of the smaller bounding radius at the start of the "
            "run; the worst, {}, by {:.4g} m ({:.3g} of the radius). Likely cause: grains "
            "placed on top of each other or outside the walls (set, read_data, create_grains)",
            sim.step, what, 100 * start_overlap_limit, worst, w->overlap, w->relative));
    }
}
} // namespace

Fix* Simulation::find_fix(const std::string& id) const {
    return find_by_id(fixes, id);
}
Compute* Simulation::find_compute(const std::string& id) const {
    return find_by_id(computes, id);
}
Dump* Simulation::find_dump(const std::string& id) const {
    return find_by_id(dumps, id);
}

void Simulation::add_fix(std::unique_ptr<Fix> fix) {
    for (auto& f : fixes)
        if (f->id() == fix->id()) { // LAMMPS: a fix with an existing ID replaces it in place
            f = std::move(fix);
            needs_setup_ = true;
            return;
        }
    fixes.push_back(std::move(fix));
    needs_setup_ = true;
}
void Simulation::remove_fix(const std::string& id) {
    remove_by_id(fixes, id, "fix");
    needs_setup_ = true;
}
void Simulation::add_compute(std::unique_ptr<Compute> compute) {
    if (find_compute(compute->id()))
        throw InputError("Reuse of compute ID '" + compute->id() + "'");
    computes.push_back(std::move(compute));
}
void Simulation::remove_compute(const std::string& id) {
    remove_by_id(computes, id, "compute");
}
void Simulation::add_dump(std::unique_ptr<Dump> dump) {
    if (find_dump(dump->id())) throw InputError("Reuse of dump ID '" + dump->id() + "'");
    dumps.push_back(std::move(dump));
}
void Simulation::remove_dump(const std::string& id) {
    remove_by_id(dumps, id, "dump");
}

double Simulation::reference(char kind, const std::string& id, int index) {
    if (kind == 'c') {
        Compute* c = find_compute(id);
        if (!c) throw InputError("Compute ID '" + id + "' does not exist");
        if (index == 0) {
            if (!c->has_scalar())
                throw InputError("Compute '" + id + "' does not compute a scalar");
            return c->scalar();
        }
        if (index < 0 || static_cast<std::size_t>(index) > c->vector_size())
            throw InputError(fmt::format("Compute '{}' vector index {} is out of range (1-{})", id,
                                         index, c->vector_size()));
        return c->vector(static_cast<std::size_t>(index));
    }
    if (kind == 'f') {
        Fix* f = find_fix(id);
        if (!f) throw InputError("Fix ID '" + id + "' does not exist");
        if (index == 0) {
            auto value = f->scalar();
            if (!value) throw InputError("Fix '" + id + "' does not compute a scalar");
            return *value;
        }
        if (index < 0 || static_cast<std::size_t>(index) > f->vector_size())
            throw InputError(fmt::format("Fix '{}' vector index {} is out of range (1-{})", id,
                                         index, f->vector_size()));
        return f->vector(static_cast<std::size_t>(index - 1));
    }
    throw InputError(fmt::format("Unknown reference kind '{}_'", kind));
}

std::optional<double> Simulation::keyword(const std::string& name) {
    if (name == "step") return static_cast<double>(step);
    if (name == "elapsed") return static_cast<double>(step - run_first);
    if (name == "time") return time;
    if (name == "dt") return dt;
    if (name == "ke") return kinetic_energy();
    if (name == "atoms" || name == "grains") return static_cast<double>(grains.count());
    if (name == "cpu") return progress.elapsed();
    if (name == "contacts") return static_cast<double>(contacts.points.size());
    if (name == "nbuild") return static_cast<double>(neighbors.builds);
    if (box.defined) {
        if (name == "lx") return box.width();
        if (name == "ly") return box.height();
        if (name == "area" || name == "vol") return box.area();
        if (name.size() == 3 || name.size() == 4 || name.size() == 5) {
            // xlo xhi ylo yhi: wall positions; f<wall> force, s<wall> stress, v<wall> velocity
            int side = Box::side_from_name(name);
            if (side >= 0) return box.wall[side].position;
            const char q = name[0];
            side = Box::side_from_name(name.substr(1));
            if (side >= 0) {
                if (q == 'f') return box.wall[side].force;
                if (q == 's') return box.stress(side);
                if (q == 'v') return box.wall[side].velocity;
                if (q == 'n') return static_cast<double>(box.wall[side].contacts);
            }
        }
    }
    return std::nullopt;
}

double Simulation::kinetic_energy() const {
    double e = 0.0;
    for (std::size_t i = 0; i < grains.count(); ++i)
        e += grains.mass[i] * norm2(grains.v[i]) +
             grains.inertia[i] * grains.omega[i] * grains.omega[i];
    return 0.5 * e;
}

double Simulation::min_grain_mass() const {
    double m = 1e300;
    for (double mi : grains.mass) m = std::min(m, mi);
    return grains.count() ? m : 0.0;
}

double Simulation::critical_timestep() const {
    if (!pair || grains.count() == 0) return 0.0;
    const double k = pair->normal_stiffness();
    return k > 0 ? std::sqrt(min_grain_mass() / k) : 0.0;
}

void Simulation::init() {
    ++serial;
    for (int h = 0; h < 6; ++h) hook_[h].clear();
    contacts_wanted_ = false;
    for (auto& c : computes) {
        c->init();
        contacts_wanted_ = contacts_wanted_ || c->needs_contacts();
    }
    for (auto& d : dumps) {
        d->init();
        contacts_wanted_ = contacts_wanted_ || d->needs_contacts();
    }
    // A setup (the run's first forces), and a pair computed outside a run, record it.
    contacts.record = contacts_wanted_;
    if (pair) pair->init();
    for (auto& f : fixes) {
        f->init();
        const unsigned m = f->hooks();
        for (int h = 0; h < 6; ++h)
            if (m & (1u << h)) hook_[h].push_back(f.get());
    }
}

void Simulation::setup() {
    // After read_restart, the saved forces are those of the step the uninterrupted run would
    // continue from; recomputing them (other velocities in the damping, Gear's corrected
    // positions) would change the run. Reused only when the deck changed nothing that matters.
    // The same holds for a run that follows another (run() leaves its fingerprint): `run 6000`
    // twice is then bit-identical to `run 12000`.
    bool resume = false;
    if (resume_fingerprint) {
        resume = *resume_fingerprint == restart::dynamics_fingerprint(*this);
        const bool after_run = run_last == step && run_last > run_first;
        if (!resume && !after_run)
            out.both("  The state changed since read_restart: the forces are recomputed\n");
        resume_fingerprint.reset();
    }
    init();
    if (!box.defined) throw InputError("Run command before the box is defined (create_box)");
    if (!pair && grains.count() > 0) throw InputError("Run with grains but no pair_style");
    if (dt <= 0.0) throw InputError("Run command before the timestep is set");
    std::vector<const Fix*> integrators;
    for (auto& f : fixes)
        if (f->integrates()) integrators.push_back(f.get());
    if (integrators.empty() && grains.count() > 0)
        out.warning("No fix integrates the grains: they will not move");
    // A grain in the groups of two integrating fixes would advance twice per step.
    for (std::size_t a = 0; a < integrators.size(); ++a)
        for (std::size_t b = a + 1; b < integrators.size(); ++b) {
            const std::uint32_t both =
                groups.bit(integrators[a]->group()) | groups.bit(integrators[b]->group());
            for (std::size_t i = 0; i < grains.count(); ++i)
                if ((grains.mask[i] & both) == both)
                    throw InputError(fmt::format(
                        "Fix {} ({}, group {}) and fix {} ({}, group {}) both integrate grain {}: "
                        "each grain may be in the group of one integrating fix only",
                        integrators[a]->id(), integrators[a]->style_name, integrators[a]->group(),
                        integrators[b]->id(), integrators[b]->style_name, integrators[b]->group(),
                        grains.tag[i]));
        }

    const double tc = critical_timestep();
    if (tc > 0) {
        out.both(
            fmt::format("  Time step {:.6g} = {:.4g} sqrt(m_min/k_n) (sqrt(m_min/k_n) = {:.6g})\n",
                        dt, dt / tc, tc));
        if (dt > 0.3 * tc)
            out.warning(fmt::format("Time step {:.6g} exceeds 0.3 sqrt(m_min/k_n) = {:.6g}: "
                                    "contacts may be unstable",
                                    dt, 0.3 * tc));
    }
    if (resume) {
        for (auto& f : fixes) f->setup();
        needs_setup_ = false;
        return;
    }
    neighbors.build(grains, shapes, box);
    neighbors.last_build_step = step;
    for (std::size_t i = 0; i < grains.count(); ++i) {
        grains.f[i] = {};
        grains.torque[i] = 0.0;
    }
    for (auto& w : box.wall) {
        w.force = w.shear = w.stiffness_sum = w.damping_sum = 0.0;
        w.contacts = 0;
    }
    ++serial;
    // The setup's contact points are always recorded, for the start-overlap check (once per
    // run, never per step).
    contacts.record = true;
    if (pair) {
        pair->compute();
        warn_start_overlaps(*this);
    }
    contacts.record = contacts_wanted_;
    if (!contacts_wanted_) contacts.clear();
    for (Fix* f : hook_[3]) f->post_force(); // forces complete at the start, as LAMMPS's setup
    for (auto& f : fixes) f->setup();
    needs_setup_ = false;
}

bool Simulation::contacts_needed_on(long long s) const {
    if (!contacts_wanted_) return false;
    if (record_contacts_every_step || record_next_step_ || s >= run_last) return true;
    if (thermo.due(s) || restart_schedule.due(s)) return true;
    for (const auto& d : dumps)
        if (d->needs_contacts() && d->due(s)) return true;
    for (const auto& f : fixes)
        if (f->reads_output_on(s)) return true;
    return false;
}

void Simulation::integrate_walls() {
    for (auto& w : box.wall) w.position += w.velocity * dt;
}

void Simulation::step_once() {
    ++step;
    ++serial;
    time += dt;
    for (Fix* f : hook_[0]) f->initial_integrate();
    integrate_walls();
    for (Fix* f : hook_[1]) f->post_integrate();
    if (neighbors.needs_rebuild(grains, shapes, step)) {
        neighbors.build(grains, shapes, box);
        neighbors.last_build_step = step;
    }
    const std::size_t n = grains.count();
    std::fill(grains.f.begin(), grains.f.begin() + static_cast<std::ptrdiff_t>(n), Vec2{});
    std::fill(grains.torque.begin(), grains.torque.begin() + static_cast<std::ptrdiff_t>(n), 0.0);
    for (auto& w : box.wall) {
        w.force = w.shear = w.stiffness_sum = w.damping_sum = 0.0;
        w.contacts = 0;
    }
    for (Fix* f : hook_[2]) f->pre_force();
    contacts.record = contacts_needed_on(step);
    record_next_step_ = false;
    if (pair) pair->compute();
    for (Fix* f : hook_[3]) f->post_force();
    for (Fix* f : hook_[4]) f->final_integrate();
    for (Fix* f : hook_[5])
        if (f->nevery <= 1 || step % f->nevery == 0) f->end_of_step();
    for (Fix* f : hook_[5])
        if (f->halt_requested()) stop_requested = true;
    // Every step, at O(1) plus one pass over the velocities: walls that crossed or a state gone
    // non-finite stop the run on the step it happens; the full check runs every check_every.
    const bool walls_crossed = box.defined && !(box.wall[xlo].position < box.wall[xhi].position &&
                                                box.wall[ylo].position < box.wall[yhi].position);
    if (walls_crossed || !velocities_finite(grains) || (check_every > 0 && step % check_every == 0))
        check_state_or_save();
}

void Simulation::check_state_or_save() {
    try {
        check_state();
    } catch (const RunError& e) {
        std::string saved;
        try {
            saved = restart::write_emergency(*this, "failed");
            for (auto& d : dumps) {
                if (d->last_written != step) {
                    d->write();
                    d->last_written = step;
                }
                d->finish();
            }
        } catch (const std::exception& inner) {
            saved += std::string(saved.empty() ? "" : "; ") + "saving failed: " + inner.what();
        }
        throw RunError(std::string(e.what()) + ". State saved for inspection: " + saved);
    }
}

void Simulation::stop_on_signal(int signal, bool in_run) {
    signals::clear_stop();
    if (!box.defined) // between commands, before create_box: there is no state to save
        throw RunError(fmt::format("Interrupted by {} at step {}; no simulation box yet, so no "
                                   "restart file was written",
                                   signals::name(signal), step));
    if (in_run && thermo.last_step != step) thermo.line(*this);
    // Snapshots still being written complete before the exit; their failure joins the message.
    std::string unwritten;
    for (auto& d : dumps) {
        try {
            d->finish();
        } catch (const std::exception& e) {
            unwritten += std::string("; ") + e.what();
        }
    }
    const std::string saved = restart::write_emergency(*this, "signal");
    out.both(fmt::format("Run interrupted by {} after step {}: restart file {} written\n",
                         signals::name(signal), step, saved));
    out.flush();
    throw RunError(fmt::format("Interrupted by {} at step {}; continue with 'read_restart {}'{}",
                               signals::name(signal), step, saved, unwritten));
}

void Simulation::output_step() {
    for (auto& d : dumps)
        if (d->due(step) && d->last_written != step) {
            d->write();
            d->last_written = step;
        }
    if (thermo.due(step)) thermo.line(*this);
}

void Simulation::check_state() {
    const std::size_t n = grains.count();
    if (box.defined) {
        if (const std::string broken = non_finite_state(box, grains); !broken.empty())
            throw RunError(fmt::format("Step {}: {}. Likely cause: the time step is too large for "
                                       "the contact stiffness (dt = {:.4g} sqrt(m_min/k_n))",
                                       step, broken, dt / std::max(critical_timestep(), 1e-300)));
        for (int axis = 0; axis < 2; ++axis) {
            const Wall& lo = box.wall[2 * axis];
            const Wall& hi = box.wall[2 * axis + 1];
            if (!(lo.position < hi.position))
                throw RunError(fmt::format(
                    "Step {}: walls {} ({:.6g}) and {} ({:.6g}) have crossed. Likely cause: a "
                    "wall moved too fast (servo gain or maximum wall speed) or a strain rate "
                    "that closes the box",
                    step, Box::name(2 * axis), lo.position, Box::name(2 * axis + 1), hi.position));
        }
    }
    for (std::size_t i = 0; i < n; ++i) {
        const bool finite = std::isfinite(grains.x[i].x) && std::isfinite(grains.x[i].y) &&
                            std::isfinite(grains.v[i].x) && std::isfinite(grains.v[i].y) &&
                            std::isfinite(grains.theta[i]) && std::isfinite(grains.omega[i]);
        if (!finite)
            throw RunError(fmt::format("Step {}: grain {} has a non-finite position or velocity. "
                                       "Likely cause: the time step is too large for the contact "
                                       "stiffness (dt = {:.4g} sqrt(m_min/k_n))",
                                       step, grains.tag[i],
                                       dt / std::max(critical_timestep(), 1e-300)));
    }
    if (box.defined) {
        for (std::size_t i = 0; i < n; ++i) {
            const double r = grains.size[i] * shapes[grains.shape[i]].bounding_radius;
            const Vec2 p = grains.x[i];
            if (p.x < box.wall[xlo].position - r || p.x > box.wall[xhi].position + r ||
                p.y < box.wall[ylo].position - r || p.y > box.wall[yhi].position + r)
                throw RunError(fmt::format(
                    "Step {}: grain {} at ({:.6g}, {:.6g}) has left the box. Likely cause: a time "
                    "step too large for the stiffness, or a wall moved too fast (servo gain or "
                    "maximum wall speed)",
                    step, grains.tag[i], p.x, p.y));
        }
    }
    // A grain crossing a large part of itself in one step: no contact can be resolved at that
    // speed, the usual first sign of a time step too large for the stiffness.
    for (std::size_t i = 0; i < n; ++i) {
        const double r = grains.size[i] * shapes[grains.shape[i]].bounding_radius;
        const double per_step = std::sqrt(norm2(grains.v[i])) * dt;
        if (r > 0 && per_step > 0.25 * r)
            throw RunError(fmt::format(
                "Step {}: grain {} moves {:.3g} of its radius per step (speed {:.4g}). Likely "
                "cause: the time step is too large for the contact stiffness (dt = {:.4g} "
                "sqrt(m_min/k_n)), or a servo gain too high",
                step, grains.tag[i], per_step / r, per_step / dt,
                dt / std::max(critical_timestep(), 1e-300)));
    }
    // Energy growth: the kinetic energy multiplied by 1e4 between two checks while the fastest
    // grain already covers 2% of its radius per step (a settling or loading run does neither).
    const double ke = kinetic_energy();
    if (checked_kinetic_energy_ > 0 && ke > 1e4 * checked_kinetic_energy_) {
        std::size_t fastest = 0;
        double fastest_ratio = 0.0;
        for (std::size_t i = 0; i < n; ++i) {
            const double r = grains.size[i] * shapes[grains.shape[i]].bounding_radius;
            const double ratio = r > 0 ? std::sqrt(norm2(grains.v[i])) * dt / r : 0.0;
            if (ratio > fastest_ratio) {
                fastest_ratio = ratio;
                fastest = i;
            }
        }
        if (fastest_ratio > 0.02)
            throw RunError(fmt::format(
                "Step {}: the kinetic energy grew {:.3g} times since step {} (fastest grain {}). "
                "Likely cause: the time step is too large for the contact stiffness (dt = {:.4g} "
                "sqrt(m_min/k_n)), or a servo gain too high",
                step, ke / checked_kinetic_energy_, step - check_every, grains.tag[fastest],
                dt / std::max(critical_timestep(), 1e-300)));
    }
    checked_kinetic_energy_ = ke;
    if (pair) {
        const double h = pair->max_relative_overlap();
        if (h > 0.5)
            throw RunError(fmt::format("Step {}: an overlap reached {:.3g} of a grain's size. "
                                       "Likely cause: the stiffness is too low for the load, or "
                                       "the time step too large",
                                       step, h));
    }
}

void Simulation::run(long long n, bool pre, bool post) {
    if (n < 0) throw InputError("Invalid run length " + std::to_string(n));
    // The run's window is known before its setup, whose fixes may evaluate ramp() (LAMMPS sets
    // update->beginstep and endstep first too).
    run_first = step;
    run_last = step + n;
    running = true;
    struct EndOfRun {
        bool& flag;
        ~EndOfRun() { flag = false; }
    } end_of_run{running};
    if (pre || needs_setup_)
        setup();
    else
        init();
    stop_requested = false;
    for (auto& f : fixes) f->clear_halt();
    // The progress line follows the first fix halt with an ordering condition, else the first
    // with any condition.
    const HaltReport* halt = nullptr;
    for (auto& f : fixes)
        if (const HaltReport* r = f->halt_report(); r && (!halt || (r->ordered && !halt->ordered)))
            halt = r;
    progress.start(run_first, run_last, halt);
    thermo.header(*this);
    thermo.line(*this);
    for (auto& d : dumps)
        if (d->due(step) && d->last_written != step) {
            d->write();
            d->last_written = step;
        }
    if (const int signal = signals::pending_stop()) stop_on_signal(signal);
    const auto advance = [&] {
        step_once();
        output_step();
        restart::write_periodic(*this);
        progress.update(step, out);
    };
    while (step < run_last && !stop_requested) {
        advance();
        if (const int signal = signals::pending_stop()) {
            // The stop's thermo line and restart file read the contact table: when this step
            // did not record it, the run stops after one more step that does.
            if (contacts_wanted_ && contacts.step != step && step < run_last) {
                record_next_step_ = true;
                advance();
            }
            stop_on_signal(signal);
        }
    }
    if (thermo.last_step != step) thermo.line(*this);
    for (auto& d : dumps) d->finish(); // the run's files are whole when it returns
    // The next run continues from this step's forces, as after read_restart, unless the deck
    // changes what drives the dynamics in between (setup compares the fingerprint).
    resume_fingerprint = restart::dynamics_fingerprint(*this);
    const double seconds = progress.elapsed();
    const long long steps = step - run_first;
    out.both(fmt::format("Loop time of {:.6g} on 1 procs for {} steps with {} atoms\n\n", seconds,
                         steps, grains.count()));
    if (post && steps > 0 && grains.count() > 0 && seconds > 0)
        out.both(fmt::format("Performance: {:.6g} ns/grain-step, {:.6g} steps/s\n\n",
                             1e9 * seconds /
                                 (static_cast<double>(steps) * static_cast<double>(grains.count())),
                             static_cast<double>(steps) / seconds));
    if (stop_requested) {
        std::string reason;
        for (auto& f : fixes)
            if (f->halt_requested()) {
                reason =
                    f->halt_reason().empty() ? "requested by fix " + f->id() : f->halt_reason();
                break;
            }
        out.both(fmt::format("Run stopped early at step {}{}{}\n", step, reason.empty() ? "" : ": ",
                             reason));
    }
}

} // namespace granula
