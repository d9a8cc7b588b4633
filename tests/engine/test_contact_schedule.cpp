// The contact table is recorded only on the steps whose output reads it (Simulation::
// contacts_needed_on): thermo and contact-dump steps, periodic restarts, fixes that evaluate
// variables (halt, ave/time, servo targets given as variables), the run's first and last steps,
// and one more step before a signal stop. A run so scheduled must print exactly what the same run
// recording every step prints, and must not read a stale table anywhere.
#include "input/Interpreter.h"
#include "output/Output.h"
#include "run/Simulation.h"
#include "support/ChildProcess.h"
#include "support/Deck.h"
#include "support/TempDir.h"

#include <gtest/gtest.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

namespace granula::test {
namespace {

namespace fs = std::filesystem;

/// Hexagons collapsing into a pile under gravity: contacts appear, change type and settle.
std::string scene() {
    return "units si\n"
           "region box block 0 0.024 0 0.024\n"
           "create_box box\n"
           "create_grains 60 shape hexagon alpha 0.3 radius 0.001 area_ratio 2 density 2600 "
           "seed 11\n"
           "pair_style polygon/shadow\n"
           "pair_coeff * * kn 1e6 mu 0.5 damping 0.1\n"
           "timestep 1e-5\n"
           "fix move all verlet\n"
           "fix down all gravity 100 vector 0 -1\n"
           "compute z all coordination\n"
           "compute types all contacts\n"
           "variable zz equal c_z\n";
}

/// The thermo rows a deck prints (lines that start with a step number), run with or without
/// the table recorded on every step.
std::vector<std::string> thermo_rows(const std::string& deck, bool every_step,
                                     const fs::path& screen) {
    {
        Output out;
        out.set_screen(screen.string());
        Interpreter in(out);
        in.sim().record_contacts_every_step = every_step;
        std::istringstream text(deck);
        for (std::string line; std::getline(text, line);)
            if (!line.empty()) in.one(line);
        out.flush();
    }
    std::ifstream f(screen);
    std::vector<std::string> rows;
    for (std::string line; std::getline(f, line);) {
        std::istringstream words(line);
        std::string first;
        words >> first;
        if (!first.empty() && first.find_first_not_of("0123456789") == std::string::npos)
            rows.push_back(line);
    }
    return rows;
}

TEST(ContactSchedule, ScheduledRunPrintsWhatRecordingEveryStepPrints) {
    TempDir dir("contact-schedule");
    // After 1,700 steps of fall, the pile forms: z* grows from 0. Then thermo every 50; ave/time
    // samples on 1721, 1728, 1735 and every 35 after; halt reads c_z every 10 steps through a
    // variable; a restart every 45 carries the table; the run ends at 1930 (not a thermo step),
    // and a second run of 17 follows. Each reads the table on its own steps.
    const std::string deck =
        scene() + "run 1700\n" +
        "fix av all ave/time 7 3 35 c_z c_types[1]\n"
        "fix stop all halt 10 v_zz < -1 error continue\n"
        "restart 45 " +
        (dir.path / "ck.*.restart").string() +
        "\n"
        "thermo_style custom step c_z c_types[1] c_types[2] f_av[1] f_av[2] ke\n"
        "thermo_modify format float %.15g\n"
        "thermo 50\n"
        "run 230\n"
        "run 17\n";
    const auto scheduled = thermo_rows(deck, false, dir.path / "a.txt");
    const auto every = thermo_rows(deck, true, dir.path / "b.txt");
    ASSERT_EQ(scheduled.size(), every.size());
    ASSERT_EQ(scheduled.size(), 10u); // 0, 1700; 1700, 1750, ..., 1900, 1930; 1930, 1947
    for (std::size_t k = 0; k < scheduled.size(); ++k) EXPECT_EQ(scheduled[k], every[k]) << k;
    // The contacts are there and changing: z* and the neighbour contacts N* grow over the window.
    const auto values = [](const std::string& row) {
        std::istringstream in(row);
        long long step = 0;
        double z = 0.0, contacts = 0.0;
        in >> step >> z >> contacts;
        return std::tuple{step, z, contacts};
    };
    const auto [first_step, z_first, n_first] = values(scheduled[2]);
    const auto [last_step, z_last, n_last] = values(scheduled.back());
    EXPECT_EQ(first_step, 1700);
    EXPECT_EQ(last_step, 1947);
    EXPECT_GT(n_last, n_first);
    EXPECT_GT(z_last, 1.0);

    // A restart written on a step of its schedule holds that step's table: a compute read right
    // after read_restart is current.
    Deck reader;
    reader.run("read_restart " + (dir.path / "ck.1890.restart").string());
    EXPECT_EQ(reader.sim().contacts.step, 1890);
    EXPECT_EQ(reader.error("print $(c_z)"), "no error");
}

TEST(ContactSchedule, OnlyTheStepsThatReadOutput) {
    TempDir dir("contact-schedule-steps");
    Deck d;
    d.run(scene() +
          "thermo 50\n"
          "restart 45 " +
          (dir.path / "ck.*.restart").string() +
          "\n"
          "dump grains all vtk 40 " +
          (dir.path / "d.*.vtp").string() +
          " fields contacts\n"
          "run 100\n");
    const Simulation& sim = d.sim();
    EXPECT_EQ(sim.contacts.step, 100);
    int recorded = 0;
    for (long long s = 1; s < 100; ++s) {
        const bool expected = s % 50 == 0 || s % 45 == 0 || s % 40 == 0;
        EXPECT_EQ(sim.contacts_needed_on(s), expected) << "step " << s;
        recorded += expected ? 1 : 0;
    }
    EXPECT_EQ(recorded, 5);                   // 40, 45, 50, 80, 90 of 99
    EXPECT_TRUE(sim.contacts_needed_on(100)); // the run's last step

    // A dump without contacts does not ask for them; a halt (a variable read) every 10 does.
    Deck e;
    e.run(scene() +
          "thermo 0\n"
          "dump grains all vtk 40 " +
          (dir.path / "e.*.vtp").string() +
          " fields grains walls\n"
          "fix stop all halt 10 v_zz < -1\n"
          "run 60\n");
    for (long long s = 1; s < 60; ++s)
        EXPECT_EQ(e.sim().contacts_needed_on(s), s % 10 == 0) << "step " << s;

    // Nothing reads the table: never recorded, not even at the end.
    Deck f;
    f.run("units si\nregion box block 0 0.03 0 0.03\ncreate_box box\n"
          "create_grains 20 shape hexagon alpha 0.3 radius 0.001 density 2600 seed 3\n"
          "pair_style polygon/shadow\npair_coeff * * kn 1e5 mu 0.5\ntimestep 2e-5\n"
          "fix move all verlet\nthermo 10\nrun 30\n");
    for (long long s = 0; s <= 30; ++s) EXPECT_FALSE(f.sim().contacts_needed_on(s));
    EXPECT_TRUE(f.sim().contacts.points.empty());
}

TEST(ContactSchedule, SignalStopWaitsForARecordedStep) {
    TempDir dir("contact-schedule-signal");
    // z* in thermo every 10^6 steps and a checkpoint every 500: Ctrl-C lands on a step that did
    // not record the table, yet the stop's thermo line and restart read it.
    const pid_t pid = start_granula(dir.path, scene() + "thermo_style custom step c_z\n"
                                                        "thermo 1000000\n"
                                                        "restart 500 ck.*.restart\n"
                                                        "run 1000000000\n");
    ASSERT_GT(pid, 0);
    ASSERT_TRUE(wait_for_file(dir.path / "ck.500.restart", 60)) << read_text(dir.path / "log.txt");
    kill(pid, SIGINT);
    const int status = wait_status(pid, 60);
    ASSERT_NE(status, -1) << "the child did not stop";
    ASSERT_TRUE(WIFEXITED(status));
    const std::string log = read_text(dir.path / "log.txt");
    EXPECT_EQ(log.find("contact table"), std::string::npos) << log; // no stale-table error
    const std::string marker = "Interrupted by SIGINT at step ";
    const auto at = log.find(marker);
    ASSERT_NE(at, std::string::npos) << log;
    const long long step = std::stoll(log.substr(at + marker.size()));
    // The stop's thermo line, with z*, on the step the run stopped at.
    std::istringstream lines(log);
    bool printed = false;
    for (std::string line; std::getline(lines, line);) {
        std::istringstream words(line);
        long long s = -1;
        double z = -1.0;
        if (words >> s >> z && s == step) printed = z >= 0.0;
    }
    EXPECT_TRUE(printed) << log;
    // Its restart holds that step's table: z* reads back on the step itself.
    Deck reader;
    reader.run("read_restart " + (dir.path / ("ck." + std::to_string(step) + ".restart")).string());
    EXPECT_EQ(reader.sim().contacts.step, step);
    EXPECT_EQ(reader.error("print $(c_z)"), "no error");
}

} // namespace
} // namespace granula::test
