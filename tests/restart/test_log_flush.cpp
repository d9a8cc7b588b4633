// Issue 29: the log reaches the disk at each thermo line, so a run killed (SIGKILL) in its first
// seconds leaves its log up to the last thermo line instead of an empty file.
#include "support/ChildProcess.h"
#include "support/TempDir.h"

#include <gtest/gtest.h>

#include <csignal>
#include <string>

namespace granula {
namespace {

TEST(LogFlush, KilledRunKeepsItsThermoLines) {
    test::TempDir dir;
    const pid_t pid = test::start_granula(
        dir.path, "units si\nregion box block 0 0.02 0 0.02\ncreate_box box\n"
                  "create_grains 40 shape clump alpha 0.3 radius 0.001 area_ratio 2 density "
                  "2600 seed 7\npair_style clump\npair_coeff * * kn 1e5 mu 0.5 damping 0.1\n"
                  "timestep 2e-5\nfix move all verlet\nfix down all gravity 9.81 vector 0 -1\n"
                  "thermo 1000\nrestart 500 ck.*.restart\nrun 1000000000\n");
    ASSERT_GT(pid, 0);
    ASSERT_TRUE(test::wait_for_file(dir.path / "ck.3000.restart", 60));
    kill(pid, SIGKILL);
    test::wait_status(pid, 10);
    const std::string log = test::read_text(dir.path / "log.txt");
    EXPECT_NE(log.find("Granula ("), std::string::npos) << log;
    EXPECT_NE(log.find("Step"), std::string::npos) << log;
    EXPECT_NE(log.find("\n    2000 "), std::string::npos) << log;
}

} // namespace
} // namespace granula
