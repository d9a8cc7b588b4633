// Failure handling (issue 8): a blown-up run stops at the periodic check with an error naming
// the step, a grain and the likely cause, and leaves a restart file for inspection; SIGTERM on a
// real child process ends the run after the step in progress with a readable restart file and a
// non-zero exit status.
#include "input/Interpreter.h"
#include "output/Output.h"
#include "restart/Restart.h"
#include "run/Simulation.h"
#include "support/ChildProcess.h"
#include "support/Deck.h"
#include "support/TempDir.h"

#include <gtest/gtest.h>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

namespace granula {
namespace {

namespace fs = std::filesystem;
using test::TempDir;

using test::Deck;

/// Trimers falling on the floor; kn = 1e5 N/m gives sqrt(m_min/k_n) ~ 2e-4 s for these grains.
std::string scene(double dt) {
    std::ostringstream s;
    s << "units si\n"
         "region box block 0 0.02 0 0.02\n"
         "create_box box\n"
         "create_grains 40 shape clump alpha 0.3 radius 0.001 area_ratio 2 density 2600 seed 7\n"
         "pair_style clump\n"
         "pair_coeff * * kn 1e5 mu 0.5 damping 0.1\n"
         "timestep "
      << dt
      << "\n"
         "fix move all verlet\n"
         "fix down all gravity 9.81 vector 0 -1\n"
         "thermo 0\n";
    return s.str();
}

TEST(FailureHandling, UnstableTimeStepIsCaught) {
    TempDir dir("blowup");
    Deck stable;
    stable.run(scene(2e-5) + "restart 1000000 " + (dir.path / "ck.*").string());
    EXPECT_EQ(stable.error("run 4000"), "no error"); // the check does not fire on a sound run

    Deck unstable;
    unstable.run(scene(6e-4) + "restart 1000000 " + (dir.path / "ck.*").string());
    const double tc = unstable.sim().critical_timestep();
    ASSERT_GT(tc, 0.0);
    ASSERT_GT(6e-4 / tc, 2.0); // beyond Verlet's stability limit omega dt = 2 for any pair
    const std::string e = unstable.error("run 20000");
    ASSERT_NE(e, "no error");
    EXPECT_NE(e.find("Step "), std::string::npos) << e;
    EXPECT_NE(e.find("grain "), std::string::npos) << e;
    EXPECT_NE(e.find("time step"), std::string::npos) << e;
    const long long failed_step = unstable.sim().step;
    // found on the step the state went non-finite (issue 29), not at the periodic check
    EXPECT_LT(failed_step, 1000);
    EXPECT_NE(e.find("Step " + std::to_string(failed_step)), std::string::npos) << e;
    // and the non-finite state is not saved as if it were a state
    EXPECT_NE(e.find("non-finite"), std::string::npos) << e;
    EXPECT_NE(e.find("saving failed"), std::string::npos) << e;
    EXPECT_FALSE(
        fs::exists(dir.path / ("granula." + std::to_string(failed_step) + ".failed.restart")));
}

void expect_clean_stop(int signal, const char* name) {
    TempDir dir(name);
    const pid_t pid =
        test::start_granula(dir.path, scene(2e-5) + "restart 500 ck.*.restart\nrun 1000000000\n");
    ASSERT_GT(pid, 0);
    // Running: the first checkpoint exists (the handlers are installed before the deck runs).
    ASSERT_TRUE(test::wait_for_file(dir.path / "ck.500.restart", 60))
        << test::read_text(dir.path / "log.txt");
    kill(pid, signal);
    const int status = test::wait_status(pid, 60);
    ASSERT_NE(status, -1) << "the child did not stop on " << name;
    ASSERT_TRUE(WIFEXITED(status)) << "killed by the signal instead of stopping cleanly";
    EXPECT_NE(WEXITSTATUS(status), 0);

    const std::string log = test::read_text(dir.path / "log.txt");
    const std::string marker = std::string("Interrupted by ") + name + " at step ";
    const auto at = log.find(marker);
    ASSERT_NE(at, std::string::npos) << log;
    const long long step = std::stoll(log.substr(at + marker.size()));
    EXPECT_GE(step, 500);
    const fs::path file = dir.path / ("ck." + std::to_string(step) + ".restart");
    ASSERT_TRUE(fs::exists(file)) << log;
    Deck reader;
    reader.run("read_restart " + file.string());
    EXPECT_EQ(reader.sim().step, step);
    EXPECT_EQ(reader.sim().grains.count(), 40u);
    EXPECT_EQ(reader.error("run 100"), "no error"); // and the run goes on from it
    EXPECT_EQ(reader.sim().step, step + 100);
}

TEST(FailureHandling, SigtermWritesRestartAndExitsNonZero) {
    expect_clean_stop(SIGTERM, "SIGTERM");
}
TEST(FailureHandling, SigintWritesRestartAndExitsNonZero) {
    expect_clean_stop(SIGINT, "SIGINT");
}

} // namespace
} // namespace granula
