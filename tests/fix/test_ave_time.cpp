// fix ave/time: the averages of LAMMPS's Nevery/Nrepeat/Nfreq scheme, computed by hand, in
// LAMMPS's file format. The expected files are those /usr/bin/lmp (LAMMPS 29 Sep 2021) wrote for
// the same averaging of the same variables (deck in the comment of each test).
#include "input/Interpreter.h"
#include "output/Output.h"
#include "run/Simulation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>

namespace granula {
namespace {

std::string read(const std::filesystem::path& p) {
    std::ifstream in(p);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

struct Deck {
    Output out;
    Interpreter in{out};
    std::filesystem::path dir;
    Deck() {
        out.set_screen("none");
        dir = std::filesystem::temp_directory_path() /
              ("granula_ave_time_" +
               std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "_" +
               ::testing::UnitTest::GetInstance()->current_test_info()->name());
        std::filesystem::remove_all(dir);
        std::filesystem::create_directories(dir);
        for (const char* line :
             {"units si", "dimension 2", "region box block 0 5 0 4", "create_box box",
              "timestep 0.001", "variable a equal step*2", "variable b equal step*step"})
            in.one(line);
    }
    ~Deck() { std::filesystem::remove_all(dir); }
    std::string path(const std::string& name) const { return (dir / name).string(); }
};

TEST(FixAveTime, ScalarModeMatchesLammps) {
    // LAMMPS: variable a equal step*2; variable b equal step*step;
    //   fix av all ave/time 2 3 10 v_a v_b file ave.txt;  run 30
    // Samples at steps 6, 8, 10 (then 16, 18, 20 ...): a -> (12+16+20)/3 = 16,
    // b -> (36+64+100)/3 = 66.6667; at 20: 36 and (256+324+400)/3 = 326.667 ... as LAMMPS wrote:
    Deck d;
    d.in.one("fix av all ave/time 2 3 10 v_a v_b file " + d.path("ave.txt"));
    d.in.one("fix run all ave/time 2 3 10 v_a ave running file " + d.path("run.txt"));
    d.in.one("fix one all ave/time 5 1 5 v_a file " + d.path("one.txt"));
    d.in.one("run 30");
    EXPECT_EQ(read(d.path("ave.txt")), "# Time-averaged data for fix av\n"
                                       "# TimeStep v_a v_b\n"
                                       "10 16 66.6667\n"
                                       "20 36 326.667\n"
                                       "30 56 786.667\n");
    // Running: 16, (16 + 36)/2, (16 + 36 + 56)/3.
    EXPECT_EQ(read(d.path("run.txt")), "# Time-averaged data for fix run\n"
                                       "# TimeStep v_a\n"
                                       "10 16\n"
                                       "20 26\n"
                                       "30 36\n");
    // Nrepeat 1: step 0 of the run is an output step too (LAMMPS's setup).
    EXPECT_EQ(read(d.path("one.txt")), "# Time-averaged data for fix one\n"
                                       "# TimeStep v_a\n"
                                       "0 0\n5 10\n10 20\n15 30\n20 40\n25 50\n30 60\n");
    // f_ID: the last output, in variables and thermo (f_av[2] is the second value).
    Simulation& sim = d.in.sim();
    EXPECT_DOUBLE_EQ(sim.reference('f', "av", 1), 56.0);
    EXPECT_NEAR(sim.reference('f', "av", 2), (26.0 * 26 + 28 * 28 + 30 * 30) / 3.0, 1e-9);
    EXPECT_DOUBLE_EQ(sim.reference('f', "run", 0), 36.0);
    EXPECT_THROW(sim.reference('f', "av", 0), InputError); // two values: a vector, no scalar
    d.in.one("variable c equal f_run*2+f_av[1]");
    EXPECT_DOUBLE_EQ(d.in.variable_value("c"), 128.0);
    // A second run continues the schedule: next outputs at 40 and 50.
    d.in.one("run 20");
    const std::string run = read(d.path("run.txt"));
    EXPECT_NE(run.find("40 46\n50 56\n"), std::string::npos) << run; // (16+...+76)/5 = 46
}

TEST(FixAveTime, ComputeValuesVectorModeAndWindow) {
    // One disc of radius 0.5 in the 5 x 4 box: compacity pi 0.25 / 20; its vector is
    // [xi, solid area, box area]. Mode vector writes it as rows of LAMMPS's vector format.
    Deck d;
    d.in.one("create_grains single 2 2 shape disc size 0.5 density 1");
    d.in.one("pair_style clump");
    d.in.one("pair_coeff * * kn 1e5 mu 0");
    d.in.one("fix nve all verlet");
    d.in.one("compute xi all compacity");
    d.in.one("fix vec all ave/time 5 2 10 c_xi mode vector file " + d.path("vec.txt"));
    d.in.one("fix sc all ave/time 10 1 10 c_xi c_xi[3] v_a ave window 2 file " + d.path("win.txt"));
    d.in.one("fix star all ave/time 10 1 10 c_xi[*]");
    d.in.one("run 30");
    const double area = std::numbers::pi * 0.25;
    char xi[32], solid[32];
    std::snprintf(xi, sizeof xi, "%g", area / 20);
    std::snprintf(solid, sizeof solid, "%g", area);
    std::string block;
    for (int step : {10, 20, 30})
        block += std::to_string(step) + " 3\n1 " + xi + "\n2 " + solid + "\n3 20\n";
    EXPECT_EQ(read(d.path("vec.txt")), "# Time-averaged data for fix vec\n"
                                       "# TimeStep Number-of-rows\n"
                                       "# Row c_xi\n" +
                                           block);
    // Window of 2 outputs: v_a at 0, 10, 20, 30 is 0, 20, 40, 60 -> 0, 10, 30, 50.
    const std::string win = read(d.path("win.txt"));
    EXPECT_NE(win.find("# TimeStep c_xi c_xi[3] v_a\n"), std::string::npos) << win;
    EXPECT_NE(win.find(std::string("0 ") + xi + " 20 0\n10 " + xi + " 20 10\n20 " + xi +
                       " 20 30\n30 " + xi + " 20 50\n"),
              std::string::npos)
        << win;
    Simulation& sim = d.in.sim();
    EXPECT_NEAR(sim.reference('f', "vec", 2), area, 1e-12);
    EXPECT_NEAR(sim.reference('f', "star", 3), 20.0, 1e-12);
    EXPECT_NEAR(sim.reference('f', "star", 1), area / 20, 1e-12);
}

TEST(FixAveTime, BadInputIsNamed) {
    Deck d;
    d.in.one("compute xi all compacity");
    auto fails = [&](const std::string& line, const std::string& word) {
        try {
            d.in.one(line);
            ADD_FAILURE() << "no error for: " << line;
        } catch (const InputError& e) {
            EXPECT_NE(std::string(e.what()).find(word), std::string::npos) << e.what();
        }
    };
    fails("fix x all ave/time 3 2 10 v_a", "multiple"); // Nfreq not a multiple of Nevery
    fails("fix x all ave/time 5 3 10 v_a", "Nrepeat");  // Nrepeat*Nevery > Nfreq
    fails("fix x all ave/time 0 1 10 v_a", "Nevery");
    fails("fix x all ave/time 1 1 10", "Usage");
    fails("fix x all ave/time 1 1 10 file f.txt", "no values");
    fails("fix x all ave/time 1 1 10 v_a bogus 1", "bogus");
    fails("fix x all ave/time 1 1 10 v_a mode matrix", "matrix");
    fails("fix x all ave/time 1 1 10 v_a ave sometimes", "sometimes");
    fails("fix x all ave/time 1 1 10 c_nothing", "nothing");
    fails("fix x all ave/time 1 1 10 c_xi[7]", "range");
    fails("fix x all ave/time 1 1 10 v_nothing", "nothing");
    fails("fix x all ave/time 1 1 10 v_a mode vector", "v_a");
    // /dev/null is a file: no directory can be made under it (root makes any other missing one)
    fails("fix x all ave/time 1 1 10 v_a file /dev/null/dir/f.txt", "/dev/null/dir/f.txt");
}

} // namespace
} // namespace granula
