#pragma once
// A deck run in this process for the protocol fixes' tests: the interpreter builds the scene
// (create_grains places a random sample), the test then steps the Simulation itself so that it can
// watch every step. Screen output is discarded.
#include "input/Interpreter.h"
#include "output/Output.h"
#include "run/Simulation.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>

namespace granula::test {

struct ProtocolDeck {
    Output out;
    std::unique_ptr<Interpreter> in;
    ProtocolDeck() {
        out.set_screen("none");
        in = std::make_unique<Interpreter>(out);
    }
    void run(const std::string& line) { in->one(line); }
    Simulation& sim() { return in->sim(); }
    double value(const std::string& formula) { return in->evaluate(formula); }
    /// The message of a line that must fail ("no error" when it did not).
    std::string error(const std::string& line) {
        try {
            in->one(line);
        } catch (const std::exception& e) {
            return e.what();
        }
        return "no error";
    }

    /// One disc (radius 0.05 m) in the middle of a 1 m box of four walls, frictional clump pair
    /// style, velocity Verlet at time step `dt`: the smallest scene a run can have.
    void one_disc(double dt) {
        run("units si");
        run("dimension 2");
        run("region box block 0 1 0 1");
        run("create_box box");
        run("create_grains single 0.5 0.5 shape disc size 0.05 density 2000");
        run("pair_style clump");
        run("pair_coeff * * kn 1e6 mu 0.5 damping 0.1");
        run(fmt::format("timestep {:.17g}", dt));
        run("fix move all verlet");
    }

    /// A loose random sample: `n` grains (shape disc, or clump with alpha) with ex-circle areas
    /// uniform in [pi rm^2, 9 pi rm^2], bounding circles filling the fraction `fill` of a square
    /// box of four walls; frictionless unless `mu` > 0, contact damping `zeta`, time step 0.1 of
    /// sqrt(m_min / k_n), velocity Verlet.
    void loose_sample(int n, const std::string& shape, double kn, double mu = 0.0,
                      double zeta = 0.3, double fill = 0.55, int seed = 7) {
        const double rm = 1e-3;
        const double side = std::sqrt(n * 5.0 * M_PI * rm * rm / fill);
        run("units si");
        run("dimension 2");
        run(fmt::format("region box block 0 {:.17g} 0 {:.17g}", side, side));
        run("create_box box");
        run(fmt::format("create_grains {} shape {} radius {:.17g} area_ratio 9 density 2600 "
                        "seed {}",
                        n, shape, rm, seed));
        run("pair_style clump");
        run(fmt::format("pair_coeff * * kn {:.17g} ktkn 1 mu {:.17g} damping {:.17g}", kn, mu,
                        zeta));
        run("timestep 0.1 critical");
        run("fix move all verlet");
    }

    /// Largest relative deviation of the four wall stresses from `target`.
    double worst_wall_error(double target) {
        const Box& b = sim().box;
        double e = 0.0;
        for (int s = 0; s < 4; ++s) e = std::max(e, std::abs(b.stress(s) - target) / target);
        return e;
    }
};

} // namespace granula::test
