#pragma once
// A small scene builder for C++ tests: a Simulation with a box, grains, pair_style clump and an
// integrator, built without the deck interpreter, plus the energy bookkeeping the physics tests
// need (kinetic + elastic energy of the normal and tangential springs, from the contact table).
//
//   granula::test::Scene s;
//   s.box(0, 10, 0, 10);
//   s.pair("kn 1e6 mu 0.5 damping 0.1");
//   int a = s.disc({2, 5}, 1.0);
//   s.integrator("verlet");
//   s.dt(1e-4);
//   s.setup();
//   s.step(1000);
#include "api/Style.h"
#include "output/Output.h"
#include "run/Simulation.h"
#include "styles/pair/clump.h"

#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace granula::test {

/// Splits a line into words (no quoting: test input only).
inline Args words(const std::string& line) {
    std::istringstream in(line);
    Args out;
    for (std::string w; in >> w;) out.push_back(w);
    return out;
}

/// A compute that only asks the pair style to write the contact table.
class ContactRecorder : public Compute {
public:
    ContactRecorder(Simulation& sim) : Compute(sim, "test_contacts", "all") {}
    bool needs_contacts() const override { return true; }
};

class Scene {
public:
    Output out;
    Simulation sim{out};

    Scene() { out.set_screen("none"); }

    void box(double x0, double x1, double y0, double y1, bool walls = true) {
        Box& b = sim.box;
        b.wall[xlo].position = x0;
        b.wall[xhi].position = x1;
        b.wall[ylo].position = y0;
        b.wall[yhi].position = y1;
        for (auto& w : b.wall) w.exists = walls;
        b.defined = true;
    }
    /// Only the named walls exist (e.g. {ylo}).
    void walls_only(std::initializer_list<int> sides) {
        for (auto& w : sim.box.wall) w.exists = false;
        for (int s : sides) sim.box.wall[s].exists = true;
    }

    /// pair_style clump and one pair_coeff line ("kn 1e6 mu 0.5 damping 0.1"), for grains and
    /// walls; `wall_coeff` changes the walls' law afterwards.
    void pair(const std::string& coeff) {
        if (!sim.pair) {
            sim.pair = PairRegistry::instance().get("clump", "pair style")(sim, {});
            sim.pair_style = "clump";
        }
        Args a{"*", "*"};
        for (auto& w : words(coeff)) a.push_back(w);
        sim.pair->coeff(a);
    }
    void wall_coeff(const std::string& coeff) {
        Args a{"*", "wall"};
        for (auto& w : words(coeff)) a.push_back(w);
        sim.pair->coeff(a);
    }
    ClumpPair& clump() { return dynamic_cast<ClumpPair&>(*sim.pair); }
    /// Another pair style by name (call before pair(), which then sets its coefficients).
    void pair_style(const std::string& style) {
        sim.pair = PairRegistry::instance().get(style, "pair style")(sim, {});
        sim.pair_style = style;
    }
    /// The study's hexagon (ex-circle radius 1) for this alpha, created on first use.
    int hexagon_shape(double alpha) {
        std::ostringstream name;
        name.precision(17);
        name << "hexagon_" << alpha;
        int row = sim.shapes.find(name.str());
        if (row < 0) row = sim.shapes.add_hexagon(name.str(), alpha);
        return row;
    }
    /// A convex polygon shape (any orientation; recentred on its centroid).
    int polygon_shape(const std::string& name, const std::vector<Vec2>& vertices) {
        int row = sim.shapes.find(name);
        if (row < 0) row = sim.shapes.add_polygon(name, vertices);
        return row;
    }

    int disc_shape() {
        int row = sim.shapes.find("disc");
        if (row < 0) {
            row = sim.shapes.add_disc("disc");
            sim.shapes.at(row).inradius = 1.0;
        }
        return row;
    }
    /// A grain of a shape row, mass and inertia from the shape's exact area and polar moment.
    int grain(int shape, Vec2 x, double size, double angle = 0.0, double density = 1.0, Vec2 v = {},
              double omega = 0.0) {
        const ShapeInfo& s = sim.shapes[shape];
        const double m = density * s.area * size * size;
        const double I = density * s.polar_moment * size * size * size * size;
        const std::size_t row = sim.grains.add(x, angle, shape, size, density, m, I,
                                               static_cast<int>(sim.grains.count()) + 1);
        sim.grains.v[row] = v;
        sim.grains.omega[row] = omega;
        sim.neighbors.invalidate();
        return static_cast<int>(row);
    }
    int disc(Vec2 x, double radius, double density = 1.0, Vec2 v = {}, double omega = 0.0) {
        return grain(disc_shape(), x, radius, 0.0, density, v, omega);
    }

    /// A named group holding the given rows.
    void group(const std::string& name, const std::vector<int>& rows) {
        const std::uint32_t bit = sim.groups.find_or_create(name);
        for (int r : rows) sim.grains.mask[r] |= bit;
    }
    void fix(const std::string& id, const std::string& group, const std::string& style,
             const std::string& args = "") {
        sim.add_fix(FixRegistry::instance().get(style, "fix style")(sim, id, group, words(args)));
    }
    void integrator(const std::string& style, const std::string& group = "all") {
        fix("integrate", group, style);
    }
    /// fix gravity with acceleration g along (dx, dy).
    void gravity(double g, double dx, double dy) {
        fix("gravity", "all", "gravity",
            std::to_string(g) + " vector " + std::to_string(dx) + " " + std::to_string(dy));
    }
    void gravity_angle(double g, double theta) { // down the incline of angle theta along +x
        std::ostringstream a;
        a.precision(17);
        a << g << " vector " << std::sin(theta) << " " << -std::cos(theta);
        fix("gravity", "all", "gravity", a.str());
    }
    void dt(double value) { sim.dt = value; }
    void record_contacts() { sim.add_compute(std::make_unique<ContactRecorder>(sim)); }

    void setup() { sim.setup(); }
    void step(long long n = 1) {
        for (long long k = 0; k < n; ++k) sim.step_once();
    }

    /// Elastic energy of the contact springs now: sum of kn h^2 / 2 + ft^2 / (2 kt) over the
    /// contact table (needs record_contacts()). Exact for the model's linear springs.
    double elastic_energy() const {
        const auto& c = dynamic_cast<const ClumpPair&>(*sim.pair).coefficients();
        double e = 0.0;
        for (const auto& p : sim.contacts.points) {
            const ContactLaw& law = p.with_wall() ? c.wall : c.grain;
            e += 0.5 * law.kn * p.overlap * p.overlap;
            if (law.kt > 0) e += 0.5 * p.ft * p.ft / law.kt;
        }
        return e;
    }
    double energy() const { return sim.kinetic_energy() + elastic_energy(); }
    Vec2 momentum() const {
        Vec2 p;
        for (std::size_t i = 0; i < sim.grains.count(); ++i)
            p += sim.grains.mass[i] * sim.grains.v[i];
        return p;
    }
};

} // namespace granula::test
