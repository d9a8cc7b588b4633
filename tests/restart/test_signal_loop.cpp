// Issue 29: a deck that loops without a `run` (label/jump on itself, or two files jumping to each
// other) stops on SIGINT and SIGTERM before its next command, with the message and exit status of
// a signal during a run.
#include "support/ChildProcess.h"
#include "support/TempDir.h"

#include <gtest/gtest.h>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <string>
#include <sys/wait.h>
#include <thread>

namespace granula {
namespace {

namespace fs = std::filesystem;
using test::TempDir;

/// Starts `deck` (which writes started.txt before it loops), sends `signal` once it loops, and
/// returns the log; checks the exit status and that the child ended within a second.
std::string stop_loop(const fs::path& dir, const std::string& deck, int signal) {
    const pid_t pid = test::start_granula(dir, deck);
    EXPECT_GT(pid, 0);
    EXPECT_TRUE(test::wait_for_file(dir / "started.txt", 60));
    std::this_thread::sleep_for(std::chrono::milliseconds(100)); // well inside the loop
    const auto sent = std::chrono::steady_clock::now();
    kill(pid, signal);
    const int status = test::wait_status(pid, 10);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - sent).count();
    EXPECT_NE(status, -1) << "the looping deck ignored the signal";
    EXPECT_TRUE(WIFEXITED(status)) << "killed by the signal instead of stopping cleanly";
    EXPECT_EQ(WEXITSTATUS(status), 1); // as a signal during a run
    EXPECT_LT(seconds, 1.0);
    return test::read_text(dir / "log.txt");
}

const char* loop_on_itself = "print started file started.txt\n"
                             "label top\n"
                             "print tick screen no\n"
                             "jump SELF top\n";

TEST(SignalLoop, SigtermStopsDeckLoopingOnItself) {
    TempDir dir("sigloop_self");
    const std::string log = stop_loop(dir.path, loop_on_itself, SIGTERM);
    EXPECT_NE(log.find("ERROR: deck.in:"), std::string::npos) << log;
    EXPECT_NE(log.find("Interrupted by SIGTERM at step 0"), std::string::npos) << log;
}

TEST(SignalLoop, SigintStopsDeckLoopingOnItself) {
    TempDir dir("sigloop_int");
    const std::string log = stop_loop(dir.path, loop_on_itself, SIGINT);
    EXPECT_NE(log.find("Interrupted by SIGINT at step 0"), std::string::npos) << log;
}

TEST(SignalLoop, SigtermStopsTwoFilesJumpingToEachOther) {
    TempDir dir("sigloop_pair");
    std::ofstream(dir.path / "other.in") << "print tock screen no\njump deck.in\n";
    const std::string log =
        stop_loop(dir.path, "print started file started.txt\njump other.in\n", SIGTERM);
    EXPECT_NE(log.find("Interrupted by SIGTERM at step 0"), std::string::npos) << log;
}

TEST(SignalLoop, SigtermInLoopWithBoxWritesRestart) {
    TempDir dir("sigloop_box");
    const std::string log = stop_loop(dir.path,
                                      "region box block 0 1 0 1\n"
                                      "create_box box\n"
                                      "print started file started.txt\n"
                                      "label top\n"
                                      "print tick screen no\n"
                                      "jump SELF top\n",
                                      SIGTERM);
    EXPECT_NE(log.find("Run interrupted by SIGTERM after step 0: restart file granula.0.restart "
                       "written"),
              std::string::npos)
        << log;
    EXPECT_NE(log.find("Interrupted by SIGTERM at step 0; continue with 'read_restart "
                       "granula.0.restart'"),
              std::string::npos)
        << log;
    EXPECT_TRUE(fs::exists(dir.path / "granula.0.restart"));
}

} // namespace
} // namespace granula
