// Thermo output layout and formats. The deck runs two discs in free flight; the columns are
// step and equal-style variables, so the same columns can be printed by lmp (Debian LAMMPS
// 29Sep2021 - Update 2) on an atom deck with the same thermo commands: every expected block
// below is what lmp printed.
#include "input/DeckRunner.h"

#include <gtest/gtest.h>

namespace granula::test {
namespace {

const std::string scene = "units si\ndimension 2\nregion box block 0 10 0 10\ncreate_box box\n"
                          "create_grains single 3 5 shape disc size 1 density 1\n"
                          "create_grains single 7 5 shape disc size 1 density 1\n"
                          "velocity all set 0.5 0.25\npair_style clump\n"
                          "pair_coeff * * kn 1e6 mu 0.5 damping 0.1\nfix 1 all verlet\n"
                          "timestep 1e-4\nvariable a equal step*0.5\nvariable b equal 1/3\n"
                          "variable c equal -step*1e7\n";

/// The thermo block of a run: from the "Step" header to the line before "Loop time".
std::string thermo_block(const std::string& screen) {
    const std::size_t start = screen.find("Step ");
    if (start == std::string::npos) return screen;
    const std::size_t stop = screen.find("Loop time", start);
    return screen.substr(start, stop == std::string::npos ? std::string::npos : stop - start);
}

std::string run_with(const std::string& modify, const std::string& every = "2",
                     const std::string& steps = "3") {
    DeckRunner r;
    return thermo_block(r.run(scene + "thermo_style custom step v_a v_b v_c\n" + modify +
                              "\nthermo " + every + "\nrun " + steps + "\n"));
}

TEST(Thermo, DefaultLayoutIsLammps) {
    // lmp 2021: header names each followed by a blank, "%8d " integers, "%12.8g " reals
    EXPECT_EQ(run_with(""), "Step v_a v_b v_c \n"
                            "       0            0   0.33333333           -0 \n"
                            "       2            1   0.33333333    -20000000 \n"
                            "       3          1.5   0.33333333    -30000000 \n");
}

TEST(Thermo, WhichStepsArePrinted) {
    // lmp 2021: thermo 0 prints the first and last step, thermo 2 every second one and the last
    const std::string zero = run_with("", "0", "3");
    EXPECT_EQ(zero, "Step v_a v_b v_c \n"
                    "       0            0   0.33333333           -0 \n"
                    "       3          1.5   0.33333333    -30000000 \n");
    const std::string two = run_with("", "2", "5");
    EXPECT_NE(two.find("\n       4            2 "), std::string::npos) << two;
    EXPECT_NE(two.find("\n       5          2.5 "), std::string::npos) << two;
    EXPECT_EQ(two.find("\n       3 "), std::string::npos) << two;
}

TEST(Thermo, ColumnNames) {
    DeckRunner r;
    const std::string block = thermo_block(
        r.run(scene + "thermo_style custom step elapsed time dt ke atoms v_a\nrun 1\n"));
    // lmp 2021 names these columns "Step Elapsed Time Dt KinEng Atoms v_a"
    EXPECT_EQ(block.substr(0, block.find('\n')), "Step Elapsed Time Dt KinEng Atoms v_a ");
}

TEST(Thermo, ModifyFormats) {
    // each expected block: lmp 2021's output for the same thermo_modify line
    EXPECT_EQ(run_with("thermo_modify format float %10.4f"),
              "Step v_a v_b v_c \n"
              "       0     0.0000     0.3333    -0.0000 \n"
              "       2     1.0000     0.3333 -20000000.0000 \n"
              "       3     1.5000     0.3333 -30000000.0000 \n");
    EXPECT_EQ(run_with("thermo_modify format int %5d"),
              "Step v_a v_b v_c \n"
              "    0            0   0.33333333           -0 \n"
              "    2            1   0.33333333    -20000000 \n"
              "    3          1.5   0.33333333    -30000000 \n");
    EXPECT_EQ(run_with("thermo_modify format 2 %.3e"),
              "Step v_a v_b v_c \n"
              "       0 0.000e+00   0.33333333           -0 \n"
              "       2 1.000e+00   0.33333333    -20000000 \n"
              "       3 1.500e+00   0.33333333    -30000000 \n");
    EXPECT_EQ(run_with("thermo_modify format float %10.4f format 3 %.2f"),
              "Step v_a v_b v_c \n"
              "       0     0.0000 0.33    -0.0000 \n"
              "       2     1.0000 0.33 -20000000.0000 \n"
              "       3     1.5000 0.33 -30000000.0000 \n");
    EXPECT_EQ(run_with("thermo_modify format line \"%d %.3f %g %g\" format 2 %.1e"),
              "Step v_a v_b v_c \n"
              "0 0.0e+00 0.333333 -0 \n"
              "2 1.0e+00 0.333333 -2e+07 \n"
              "3 1.5e+00 0.333333 -3e+07 \n");
    // float beats line, whichever comes first
    const std::string float_wins = "Step v_a v_b v_c \n"
                                   "0     0.00     0.33    -0.00 \n"
                                   "2     1.00     0.33 -20000000.00 \n"
                                   "3     1.50     0.33 -30000000.00 \n";
    EXPECT_EQ(run_with("thermo_modify format line \"%d %.3f %g %g\" format float %8.2f"),
              float_wins);
    EXPECT_EQ(run_with("thermo_modify format float %8.2f format line \"%d %.3f %g %g\""),
              float_wins);
    EXPECT_EQ(run_with("thermo_modify format float \"%.3f;\""),
              "Step v_a v_b v_c \n"
              "       0 0.000; 0.333; -0.000; \n"
              "       2 1.000; 0.333; -20000000.000; \n"
              "       3 1.500; 0.333; -30000000.000; \n");
    // format none, and a new thermo_style, go back to the defaults
    const std::string plain = run_with("");
    EXPECT_EQ(run_with("thermo_modify format 2 %.1e format none"), plain);
    EXPECT_EQ(run_with("thermo_modify format line \"%d %.3f %g %g\"\n"
                       "thermo_style custom step v_a v_b v_c"),
              plain);
}

TEST(Thermo, BadInput) {
    DeckRunner r;
    // lmp 2021: "Thermo_modify int format does not contain d character"
    EXPECT_NE(r.error("thermo_modify format int %.3f\n").find("does not contain d character"),
              std::string::npos);
    // a deck's format never reaches printf unchecked
    EXPECT_NE(r.error("thermo_modify format float %s\n").find("'%s'"), std::string::npos);
    EXPECT_NE(r.error("thermo_modify format 1 %n\n").find("%n"), std::string::npos);
    EXPECT_NE(r.error("thermo_modify bogus 1\n").find("'bogus'"), std::string::npos);
    EXPECT_NE(r.error("thermo_style multi\n").find("'multi'"), std::string::npos);
    EXPECT_NE(r.error("thermo_style custom step c_x[0]\n").find("c_x[0]"), std::string::npos);
    EXPECT_NE(r.error("thermo -1\n").find("'-1'"), std::string::npos);
    EXPECT_NE(r.error("thermo x\n").find("'x'"), std::string::npos);
    // an unknown keyword is reported when the run starts, naming it
    EXPECT_NE(r.error(scene + "thermo_style custom step nosuch\nrun 1\n").find("'nosuch'"),
              std::string::npos);
    EXPECT_NE(r.error(scene + "thermo_style custom step v_nosuch\nrun 1\n").find("'nosuch'"),
              std::string::npos);
}

} // namespace
} // namespace granula::test
