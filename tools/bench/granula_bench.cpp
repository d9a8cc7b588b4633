// granula_bench: times Granula's contact loop on the benchmark scenes of ../shared/bench-lammps,
// with the same packing, stiffness, friction, damping and time step as the LAMMPS decks there.
//
//   granula_bench disc  FILE.data [steps] [repeats]   LAMMPS sphere data (periodic box): discs
//   granula_bench clump FILE.data [steps] [repeats]   LAMMPS data with molecule ids: trimers
//   granula_bench hex   FILE.data [steps] [repeats]   Granula data (write_data): polygons, in the
//                       box of walls they were packed in (tools/bench/prepare_hex_data)
//   options: --mu M      friction (default 0.5, as the LAMMPS decks; 0 = frictionless path)
//            --record    also fill the contact table every step (what a compute or dump read
//                        on every step costs)
//            --thermo N  z* (compute coordination) in a thermo line every N steps, as a study
//                        deck has: the table is recorded on those steps only
//            --replicate R  discs: tile the periodic packing R x R (scaling: R = 4 is 80,000)
//            --as-clumps discs through the general clump kernel (what the disc path saves)
//            --normal edge|common  hex: the polygon force direction (default edge)
//            --narrow    hex: time the narrow phase alone on the warmed-up scene, frozen
//                        (time_narrow_phase: full search, certified, reference certified)
// Prints one line per repeat and a final median line, in wall-clock and in process CPU time:
// CPU time is what to compare on a shared machine (other processes do not inflate it). Walls
// replace the periodic sides: they sit just outside the packing, fixed.
#include "api/Style.h"
#include "geometry/ShadowOverlap.h"
#include "grains/Random.h"
#include "grains/Shapes.h"
#include "input/Interpreter.h"
#include "output/Output.h"
#include "run/Simulation.h"
#include "styles/pair/polygon_shadow.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <fmt/format.h>
#include <fstream>
#include <iostream>
#include <map>
#include <numbers>
#include <set>
#include <sstream>

using namespace granula;

namespace {

struct Atom {
    long id;
    long mol;
    double diameter, x, y;
};

struct LammpsData {
    std::vector<Atom> atoms;
    double lx = 0.0, ly = 0.0; ///< periodic box lengths
};

/// Reads a LAMMPS `atom_style sphere` data file (write_data), with the `Molecules` section that
/// `fix property/atom mol` adds when `molecular`.
LammpsData read_lammps_data(const std::string& path, bool molecular) {
    std::ifstream in(path);
    if (!in) throw InputError("cannot open " + path);
    LammpsData data;
    std::map<long, std::size_t> row_of_id;
    std::string line, section;
    while (std::getline(in, line)) {
        std::istringstream ss(line);
        double lo = 0.0, hi = 0.0;
        std::string a, b;
        if (section.empty() && (ss >> lo >> hi >> a >> b)) {
            if (a == "xlo") data.lx = hi - lo;
            if (a == "ylo") data.ly = hi - lo;
            continue;
        }
        if (line.rfind("Atoms", 0) == 0 || line.rfind("Velocities", 0) == 0 ||
            line.rfind("Molecules", 0) == 0) {
            section = line.substr(0, line.find(' '));
            continue;
        }
        if (line.empty()) continue;
        std::istringstream row(line);
        if (section == "Atoms") {
            Atom at{};
            long type;
            double density, z;
            if (row >> at.id >> type >> at.diameter >> density >> at.x >> at.y >> z) {
                row_of_id[at.id] = data.atoms.size();
                data.atoms.push_back(at);
            }
        } else if (section == "Molecules" && molecular) {
            long id, mol;
            if (row >> id >> mol) data.atoms.at(row_of_id.at(id)).mol = mol;
        }
    }
    if (data.atoms.empty()) throw InputError("no atoms in " + path);
    return data;
}

/// The periodic image of `p` nearest to `ref`.
Vec2 nearest_image(Vec2 p, Vec2 ref, double lx, double ly) {
    p.x -= lx * std::round((p.x - ref.x) / lx);
    p.y -= ly * std::round((p.y - ref.y) / ly);
    return p;
}

void add_walls_around(Simulation& sim, double margin) {
    double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
    const Grains& g = sim.grains;
    for (std::size_t i = 0; i < g.count(); ++i) {
        const double r = g.size[i] * sim.shapes[g.shape[i]].bounding_radius;
        x0 = std::min(x0, g.x[i].x - r);
        x1 = std::max(x1, g.x[i].x + r);
        y0 = std::min(y0, g.x[i].y - r);
        y1 = std::max(y1, g.x[i].y + r);
    }
    sim.box.wall[xlo].position = x0 - margin;
    sim.box.wall[xhi].position = x1 + margin;
    sim.box.wall[ylo].position = y0 - margin;
    sim.box.wall[yhi].position = y1 + margin;
    for (auto& w : sim.box.wall) w.exists = true;
    sim.box.defined = true;
}

void add_grain(Simulation& sim, Vec2 x, double angle, int shape, double size, int tag) {
    const ShapeInfo& s = sim.shapes[shape];
    sim.grains.add(x, angle, shape, size, 1.0, s.area * size * size,
                   s.polar_moment * std::pow(size, 4), tag);
}

/// Orders the grains along serpentine rows of cells, as LAMMPS's default `atom_modify sort` does
/// for its atoms: neighbours in space become neighbours in memory (the data files are in id
/// order, which is random in space).
void sort_spatially(Simulation& sim) {
    Grains& g = sim.grains;
    const std::size_t n = g.count();
    double x0 = 1e300, y0 = 1e300, rmax = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
        x0 = std::min(x0, g.x[i].x);
        y0 = std::min(y0, g.x[i].y);
        rmax = std::max(rmax, g.size[i] * sim.shapes[g.shape[i]].bounding_radius);
    }
    const double cell = 2.0 * rmax;
    std::vector<std::pair<long long, std::size_t>> keys(n);
    for (std::size_t i = 0; i < n; ++i) {
        const auto cx = static_cast<long long>((g.x[i].x - x0) / cell);
        const auto cy = static_cast<long long>((g.x[i].y - y0) / cell);
        keys[i] = {cy * 1000000 + (cy % 2 ? 999999 - cx : cx), i};
    }
    std::sort(keys.begin(), keys.end());
    std::vector<std::size_t> order(n);
    for (std::size_t r = 0; r < n; ++r) order[r] = keys[r].second;
    g.permute(order);
}

double cpu_seconds() {
    timespec t{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

/// A compute that only asks the pair style to fill the contact table (--record).
class ContactRecorder : public Compute {
public:
    static constexpr const char* recorder_id = "bench_contacts";
    explicit ContactRecorder(Simulation& sim) : Compute(sim, recorder_id, "all") {}
    bool needs_contacts() const override { return true; }
};

void setup_physics(Simulation& sim, double mu) {
    sim.pair = PairRegistry::instance().get("clump", "pair style")(sim, {});
    // LAMMPS gran/hooke/history 1000 1000 5.0 0 0.5: gamma_n = 5 per unit m_eff; for the median
    // pair (m_eff ~ 7.4) that is zeta ~ 0.2 of critical, which is what we use.
    sim.pair->coeff(
        {"*", "*", "kn", "1000", "kt", "1000", "mu", fmt::format("{}", mu), "damping", "0.2"});
    sim.add_fix(FixRegistry::instance().get("verlet", "fix style")(sim, "nve", "all", {}));
    sim.neighbors.settings.skin = 0.3;
    sim.pair->init();
    sim.dt = 0.1 * std::sqrt(sim.min_grain_mass() / 1000.0);
}

/// The polygon scene: the packing read with the deck's own read_data, the LAMMPS decks' law.
void setup_polygons(Interpreter& in, const std::string& file, double mu,
                    const std::string& normal) {
    in.one("read_data " + file);
    in.one("pair_style polygon/shadow");
    // zeta 0.2 of critical per point, as the disc and clump scenes (LAMMPS's m_eff-scaled gamma).
    in.one(fmt::format("pair_coeff * * kn 1000 ktkn 1 mu {} damping 0.2 normal {}", mu, normal));
    in.one("neighbor 0.3");
    in.one("fix nve all verlet");
    in.one("timestep 0.1 critical");
}

/// Contact points, pairs in contact and edge-edge pairs of the scene now (one recorded step).
struct ContactCount {
    std::size_t points = 0, pairs = 0, edge_edge_pairs = 0, wall_points = 0;
};

ContactCount count_contacts(Simulation& sim) {
    if (sim.find_compute(ContactRecorder::recorder_id) == nullptr) // --record added it already
        sim.add_compute(std::make_unique<ContactRecorder>(sim));
    sim.run(1, true, false);
    ContactCount c;
    std::set<std::pair<int, int>> pairs, ee;
    for (const ContactPoint& p : sim.contacts.points) {
        if (p.with_wall()) {
            ++c.wall_points;
            continue;
        }
        ++c.points;
        pairs.insert({p.i, p.j});
        if (p.type == ContactType::edge_edge) ee.insert({p.i, p.j});
    }
    c.pairs = pairs.size();
    c.edge_edge_pairs = ee.size();
    return c;
}

/// hex --narrow: the narrow phase alone (collide), on the scene's neighbour pairs as they are
/// after the warm-up, frozen: every pair is searched `steps` times per repeat from the state it
/// had, in list order, in three modes: the full search (no certificate), certified with the
/// candidates evaluated (the reference certificate spent before each call), and certified with
/// the reference certificate too (ShadowCertificate). Clocks stay at 0: certificates hold.
/// Prints ns per pair (all neighbour pairs, as the pair loop visits them).
void time_narrow_phase(Simulation& sim, long long steps, int repeats) {
    const Grains& g = sim.grains;
    const Shapes& shapes = sim.shapes;
    const NeighborList& nl = sim.neighbors;
    const std::size_t n = g.count();
    std::vector<double> blocks(n * soa_stride);
    std::vector<int> vertices(n);
    for (std::size_t i = 0; i < n; ++i) {
        const ShapeInfo& s = shapes[g.shape[i]];
        if (s.count > soa_width) throw InputError("--narrow: polygons of at most 6 vertices");
        const double c = std::cos(g.theta[i]), sn = std::sin(g.theta[i]);
        double* block = &blocks[i * soa_stride];
        for (int k = 0; k < s.count; ++k)
            set_soa_edge(block, k, g.x[i] + g.size[i] * rotate(shapes.vertex[s.first + k], c, sn),
                         rotate(shapes.edge_normal[s.first + k], c, sn),
                         g.size[i] * shapes.edge_length[s.first + k]);
        pad_soa(block, s.count);
        set_soa_clock(block, 0.0, 0.0);
        vertices[i] = s.count;
    }
    const auto view = [&](std::size_t i) {
        return PolygonView{nullptr, nullptr, nullptr, vertices[i],
                           g.x[i],  nullptr, 0.0,     &blocks[i * soa_stride]};
    };
    const std::size_t pairs = nl.pair_count();
    std::vector<ShadowState> start(pairs);
    std::vector<ShadowCertificate> start_certificate(pairs);
    ShadowPoint out[4];
    for (int pass = 0; pass < 2; ++pass) // settle the states, then certify
        for (std::size_t i = 0; i < n; ++i)
            for (int p = nl.first[i]; p < nl.first[i + 1]; ++p)
                collide(view(i), view(static_cast<std::size_t>(nl.partner[p])), start[p], 0.0,
                        NormalMode::vertex_edge, out, -1.0, &start_certificate[p]);
    const char* names[3] = {"full search", "certified, candidates evaluated",
                            "certified, reference certified"};
    for (int mode = 0; mode < 3; ++mode) {
        std::vector<double> ns;
        long long sink = 0;
        for (int r = 0; r < repeats; ++r) {
            std::vector<ShadowState> state = start;
            std::vector<ShadowCertificate> certificate = start_certificate;
            const double c0 = cpu_seconds();
            for (long long step = 0; step < steps; ++step)
                for (std::size_t i = 0; i < n; ++i)
                    for (int p = nl.first[i]; p < nl.first[i + 1]; ++p) {
                        ShadowCertificate* cert = mode == 0 ? nullptr : &certificate[p];
                        if (mode == 1)
                            cert->reference_expiry = -std::numeric_limits<double>::infinity();
                        sink += collide(view(i), view(static_cast<std::size_t>(nl.partner[p])),
                                        state[p], 0.0, NormalMode::vertex_edge, out, -1.0, cert);
                    }
            ns.push_back(1e9 * (cpu_seconds() - c0) /
                         (static_cast<double>(steps) * static_cast<double>(pairs)));
        }
        std::sort(ns.begin(), ns.end());
        std::cout << fmt::format("narrow phase, {}: {:.1f} ns per neighbour pair (median of {}; "
                                 "{} pairs, {} points per pass)\n",
                                 names[mode], ns[ns.size() / 2], repeats, pairs,
                                 sink / std::max(1LL, steps * repeats));
    }
}

} // namespace

int main(int argc, char** argv) try {
    if (argc < 3) {
        std::cerr << "usage: granula_bench disc|clump|hex FILE.data [steps] [repeats]\n";
        return 2;
    }
    const std::string kind = argv[1];
    const std::string file = argv[2];
    std::vector<std::string> positional;
    double mu = 0.5;
    bool record = false, as_clumps = false, narrow = false;
    long long thermo_every = 0; // --thermo N
    std::string normal = "edge";
    int replicate = 1; // discs: tile the periodic packing R x R times (LAMMPS's replicate)
    for (int a = 3; a < argc; ++a) {
        const std::string arg = argv[a];
        if (arg == "--mu" && a + 1 < argc)
            mu = std::atof(argv[++a]);
        else if (arg == "--record")
            record = true;
        else if (arg == "--thermo" && a + 1 < argc)
            thermo_every = std::atoll(argv[++a]);
        else if (arg == "--replicate" && a + 1 < argc)
            replicate = std::atoi(argv[++a]);
        else if (arg == "--narrow")
            narrow = true;
        else if (arg == "--as-clumps")
            as_clumps = true;
        else if (arg == "--normal" && a + 1 < argc)
            normal = argv[++a];
        else
            positional.push_back(arg);
    }
    const long long steps = positional.size() > 0 ? std::atoll(positional[0].c_str()) : 20000;
    const int repeats = positional.size() > 1 ? std::atoi(positional[1].c_str()) : 3;
    Output out;
    out.set_screen("none");
    Interpreter in(out);
    Simulation& sim = in.sim();
    if (kind == "hex") {
        setup_polygons(in, file, mu, normal);
    } else if (kind == "disc") {
        const int disc = sim.shapes.add_disc("disc");
        // An (unused) clump shape in the table sends every disc through the general clump
        // kernel: member refresh and member loops, what the disc path saves.
        if (as_clumps) sim.shapes.add_trimer("unused_trimer", 0.3);
        int tag = 1;
        const LammpsData data = read_lammps_data(file, false);
        for (int ix = 0; ix < replicate; ++ix)
            for (int iy = 0; iy < replicate; ++iy)
                for (const Atom& a : data.atoms)
                    add_grain(sim, {a.x + ix * data.lx, a.y + iy * data.ly}, 0.0, disc,
                              0.5 * a.diameter, tag++);
    } else if (kind == "clump") {
        // Trimers r = d (alpha 0.5): the molecule's three discs give centre, size and angle.
        const LammpsData data = read_lammps_data(file, true);
        std::map<long, std::vector<Atom>> mols;
        for (const Atom& a : data.atoms) mols[a.mol].push_back(a);
        const int trimer = sim.shapes.add_trimer("trimer", 0.5);
        int tag = 1;
        for (auto& [mol, atoms] : mols) {
            if (atoms.size() != 3) throw InputError("molecule is not a trimer");
            Vec2 c{};
            // A clump across the periodic boundary: gather its discs around the first one.
            for (auto& a : atoms) {
                const Vec2 p =
                    nearest_image({a.x, a.y}, {atoms[0].x, atoms[0].y}, data.lx, data.ly);
                a.x = p.x;
                a.y = p.y;
                c += p;
            }
            c = (1.0 / 3.0) * c;
            const double r = 0.5 * atoms[0].diameter; // member radius = R1/2 at alpha 0.5
            const double angle = std::atan2(atoms[0].y - c.y, atoms[0].x - c.x);
            add_grain(sim, c, angle, trimer, 2.0 * r, tag++);
        }
    } else {
        throw InputError("unknown scene kind '" + kind + "'");
    }
    if (kind != "hex") { // the polygon packing is already in serpentine cell order, in its box
        sort_spatially(sim);
        add_walls_around(sim, 0.05);
        setup_physics(sim, mu);
    }
    if (record) { // every step, as a compute read on every step would have it
        sim.add_compute(std::make_unique<ContactRecorder>(sim));
        sim.record_contacts_every_step = true;
    }
    if (thermo_every > 0) { // thermo goes to the screen, which is off
        in.one("compute bench_z all coordination");
        in.one("thermo_style custom step c_bench_z");
        in.one(fmt::format("thermo {}", thermo_every));
    }
    sim.run(2000, true, false); // warm-up: springs formed, caches warm
    if (narrow) {
        if (kind != "hex") throw InputError("--narrow is for the hex scene");
        time_narrow_phase(sim, steps, repeats);
        return 0;
    }
    std::vector<double> wall_ns, cpu_ns;
    const double grain_steps = static_cast<double>(steps) * static_cast<double>(sim.grains.count());
    for (int r = 0; r < repeats; ++r) {
        const auto t0 = std::chrono::steady_clock::now();
        const double c0 = cpu_seconds();
        sim.run(steps, false, false);
        const double cpu = cpu_seconds() - c0;
        const double s =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        wall_ns.push_back(1e9 * s / grain_steps);
        cpu_ns.push_back(1e9 * cpu / grain_steps);
        std::cout << fmt::format("repeat {}: {:.1f} ns/grain-step wall, {:.1f} cpu ({} grains, {} "
                                 "steps, {} contacts, {} neighbour builds)\n",
                                 r + 1, wall_ns.back(), cpu_ns.back(), sim.grains.count(), steps,
                                 sim.contacts.points.size(), sim.neighbors.builds);
    }
    if (kind == "hex") {
        if (const auto* poly = dynamic_cast<const PolygonShadowPair*>(sim.pair.get()))
            std::cout << fmt::format("narrow phase: {} of {} neighbour pairs certified, {} with "
                                     "their reference edge too, {} through the register path\n",
                                     poly->certified_pairs(), sim.neighbors.pair_count(),
                                     poly->reference_certified_pairs(),
                                     poly->register_path_pairs());
        const ContactCount c = count_contacts(sim);
        std::cout << fmt::format("contacts: {} grain-grain points in {} pairs ({} edge-edge), {} "
                                 "wall points, z = {:.3f}; {} neighbour pairs\n",
                                 c.points, c.pairs, c.edge_edge_pairs, c.wall_points,
                                 2.0 * static_cast<double>(c.pairs) /
                                     static_cast<double>(sim.grains.count()),
                                 sim.neighbors.pair_count());
    }
    std::sort(wall_ns.begin(), wall_ns.end());
    std::sort(cpu_ns.begin(), cpu_ns.end());
    std::cout << fmt::format("median {:.1f} ns/grain-step wall, {:.1f} cpu\n",
                             wall_ns[wall_ns.size() / 2], cpu_ns[cpu_ns.size() / 2]);
    return 0;
} catch (const std::exception& e) {
    std::cerr << "ERROR: " << e.what() << "\n";
    return 1;
}
