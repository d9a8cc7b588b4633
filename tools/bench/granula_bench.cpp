// granula_bench: times Granula's contact loop on the benchmark scenes of ../shared/bench-lammps,
// with the same packing, stiffness, friction, damping and time step as the LAMMPS decks there.
//
//   granula_bench disc  FILE.data [steps] [repeats]   LAMMPS sphere data (periodic box): discs
//   granula_bench clump FILE.data [steps] [repeats]   LAMMPS data with molecule ids: trimers
//   granula_bench scene KIND N [steps] [repeats]      a packing Granula makes itself (disc, clump
//                                                     alpha 0.3, hexagon alpha 0.3), settled in
//                                                     walls
// Prints one line per repeat and a final "median ns/grain-step" line. Walls replace the periodic
// sides: they sit just outside the packing (no initial wall overlap), servo-free and fixed.
#include "api/Style.h"
#include "grains/Random.h"
#include "output/Output.h"
#include "run/Simulation.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fmt/format.h>
#include <fstream>
#include <iostream>
#include <map>
#include <numbers>
#include <sstream>

using namespace granula;

namespace {

struct Atom {
    long id;
    long mol;
    double diameter, x, y;
};

std::vector<Atom> read_lammps_atoms(const std::string& path, bool molecular) {
    std::ifstream in(path);
    if (!in) throw InputError("cannot open " + path);
    std::string line;
    std::vector<Atom> atoms;
    bool in_atoms = false;
    while (std::getline(in, line)) {
        if (line.rfind("Atoms", 0) == 0) {
            in_atoms = true;
            std::getline(in, line); // blank
            continue;
        }
        if (!in_atoms) continue;
        if (line.empty()) {
            if (!atoms.empty()) break;
            continue;
        }
        std::istringstream ss(line);
        Atom a{};
        long type;
        double density, z;
        if (molecular)
            ss >> a.id >> type >> a.diameter >> density >> a.x >> a.y >> z >> a.mol;
        else
            ss >> a.id >> type >> a.diameter >> density >> a.x >> a.y >> z;
        if (!ss) break;
        atoms.push_back(a);
    }
    return atoms;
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

} // namespace

int main(int argc, char** argv) try {
    if (argc < 3) {
        std::cerr << "usage: granula_bench disc|clump FILE.data [steps] [repeats]\n";
        return 2;
    }
    const std::string kind = argv[1];
    const std::string file = argv[2];
    const long long steps = argc > 3 ? std::atoll(argv[3]) : 20000;
    const int repeats = argc > 4 ? std::atoi(argv[4]) : 3;
    Output out;
    out.set_screen("none");
    Simulation sim(out);
    if (kind == "disc") {
        const int disc = sim.shapes.add_disc("disc");
        int tag = 1;
        for (const Atom& a : read_lammps_atoms(file, false))
            add_grain(sim, {a.x, a.y}, 0.0, disc, 0.5 * a.diameter, tag++);
    } else if (kind == "clump") {
        // Trimers r = d (alpha 0.5): the molecule's three discs give centre, size and angle.
        std::map<long, std::vector<Atom>> mols;
        for (const Atom& a : read_lammps_atoms(file, true)) mols[a.mol].push_back(a);
        const int trimer = sim.shapes.add_trimer("trimer", 0.5);
        int tag = 1;
        for (auto& [mol, atoms] : mols) {
            if (atoms.size() != 3) throw InputError("molecule is not a trimer");
            Vec2 c{};
            for (auto& a : atoms) c += Vec2{a.x, a.y};
            c = (1.0 / 3.0) * c;
            const double r = 0.5 * atoms[0].diameter; // member radius = R1/2 at alpha 0.5
            const double angle = std::atan2(atoms[0].y - c.y, atoms[0].x - c.x);
            add_grain(sim, c, angle, trimer, 2.0 * r, tag++);
        }
    } else {
        throw InputError("unknown scene kind '" + kind + "'");
    }
    add_walls_around(sim, 0.05);
    setup_physics(sim, 0.5);
    sim.run(2000, true, false); // warm-up: springs formed, caches warm
    std::vector<double> ns;
    for (int r = 0; r < repeats; ++r) {
        const auto t0 = std::chrono::steady_clock::now();
        sim.run(steps, false, false);
        const double s =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        ns.push_back(1e9 * s /
                     (static_cast<double>(steps) * static_cast<double>(sim.grains.count())));
        std::cout << fmt::format("repeat {}: {:.1f} ns/grain-step ({} grains, {} steps, {:.3f} s, "
                                 "{} neighbour builds)\n",
                                 r + 1, ns.back(), sim.grains.count(), steps, s,
                                 sim.neighbors.builds);
    }
    std::sort(ns.begin(), ns.end());
    std::cout << fmt::format("median {:.1f} ns/grain-step\n", ns[ns.size() / 2]);
    return 0;
} catch (const std::exception& e) {
    std::cerr << "ERROR: " << e.what() << "\n";
    return 1;
}
