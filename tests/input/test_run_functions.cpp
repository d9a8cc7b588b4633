// ramp(), vdisplace(), swiggle() and cwiggle() inside a run, with LAMMPS's definitions (from the
// run's first step), refused between runs; the servo wall of doc/styles/fix/servo_wall.md
// follows a ramped stress.
#include "tests/fix/ProtocolDeck.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace granula::test {
namespace {

/// The rows (step, values...) of a fix ave/time file.
std::vector<std::vector<double>> rows(const std::string& path) {
    std::ifstream f(path);
    std::vector<std::vector<double>> out;
    for (std::string line; std::getline(f, line);) {
        if (line.empty() || line[0] == '#') continue;
        std::istringstream s(line);
        std::vector<double> r;
        for (double v; s >> v;) r.push_back(v);
        out.push_back(r);
    }
    return out;
}

TEST(RunFunctions, FollowTheRunFromItsFirstStep) {
    ProtocolDeck d;
    d.one_disc(1e-3);
    d.run("run 5"); // the next run starts at step 5: the functions count from there
    d.run("variable r equal ramp(0,10)");
    d.run("variable v equal vdisplace(1,2)");
    d.run("variable s equal swiggle(0,1,0.008)");
    d.run("variable c equal cwiggle(0,1,0.008)");
    const std::string path = ::testing::TempDir() + "granula-run-functions.txt";
    d.run("fix av all ave/time 1 1 1 v_r v_v v_s v_c file " + path);
    d.run("run 10");
    d.run("unfix av");
    const auto r = rows(path);
    ASSERT_EQ(r.size(), 11u); // steps 5 (the run's setup) to 15
    for (const auto& row : r) {
        const double k = row[0] - 5.0, delta = 1e-3 * k, omega = 2.0 * M_PI / 0.008;
        EXPECT_NEAR(row[1], k, 1e-5 * (1 + k)) << "ramp at step " << row[0];
        EXPECT_NEAR(row[2], 1.0 + 2.0 * delta, 1e-6) << "vdisplace at step " << row[0];
        EXPECT_NEAR(row[3], std::sin(omega * delta), 1e-5) << "swiggle at step " << row[0];
        EXPECT_NEAR(row[4], 1.0 - std::cos(omega * delta), 1e-5) << "cwiggle at step " << row[0];
    }
    EXPECT_NE(d.error("print \"$(v_r)\"").find("Cannot use ramp in variable formula between runs"),
              std::string::npos);
    d.run("variable z equal swiggle(0,1,0)");
    d.run("fix bad all ave/time 1 1 1 v_z");
    EXPECT_NE(d.error("run 1").find("period z != 0"), std::string::npos);
}

TEST(RunFunctions, ServoWallFollowsARampedStress) {
    ProtocolDeck d;
    d.loose_sample(60, "disc", 1e6);
    d.run("variable target equal ramp(500,1e4)");
    d.run("fix servo all servo/wall xlo xhi ylo yhi stress v_target");
    EXPECT_EQ(d.error("run 2000"), "no error");
}

} // namespace
} // namespace granula::test
