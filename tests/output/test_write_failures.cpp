// Writes that fail (issue 1): a full disk stops the run with an error that names the file and
// the system's reason, located at the deck line, with a non-zero exit status. /dev/full fails
// every write with ENOSPC; the atomic writers (temporary file, then rename) are filled up on a
// tiny tmpfs and must leave the previous complete file as it was.
#include "support/ChildProcess.h"
#include "support/Deck.h"
#include "support/TempDir.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <sys/mount.h>
#include <sys/wait.h>

namespace granula {
namespace {

namespace fs = std::filesystem;
using test::Deck;
using test::TempDir;

constexpr const char* full = "No space left on device";

/// Grains falling on the floor: enough for a data file, a restart and a dump.
const std::string scene = "units si\n"
                          "region box block 0 0.02 0 0.02\n"
                          "create_box box\n"
                          "create_grains 20 shape clump alpha 0.3 radius 0.001 area_ratio 2 "
                          "density 2600 seed 7\n"
                          "pair_style clump\n"
                          "pair_coeff * * kn 1e5 mu 0.5 damping 0.1\n"
                          "timestep 2e-5\n"
                          "fix move all verlet\n"
                          "fix down all gravity 9.81 vector 0 -1\n"
                          "thermo 0\n";

struct ChildRun {
    int exit_status = -1; ///< -1: did not exit normally
    std::string stderr_text, log;
};

ChildRun run_child(const TempDir& dir, const std::string& deck) {
    const pid_t pid = test::start_granula(dir.path, deck);
    const int status = test::wait_status(pid, 60);
    ChildRun r;
    if (status != -1 && WIFEXITED(status)) r.exit_status = WEXITSTATUS(status);
    r.stderr_text = test::read_text(dir.path / "stderr.txt");
    r.log = test::read_text(dir.path / "log.txt");
    return r;
}

TEST(WriteFailure, LogOnFullDiskStopsTheRun) {
    TempDir dir;
    const ChildRun r = run_child(dir, "print before\nlog /dev/full\nprint lost\nprint never\n");
    EXPECT_EQ(r.exit_status, 1) << r.stderr_text;
    EXPECT_NE(r.stderr_text.find(std::string("ERROR: deck.in:3: Cannot write logfile "
                                             "'/dev/full': ") +
                                 full),
              std::string::npos)
        << r.stderr_text;
    EXPECT_NE(r.log.find("before"), std::string::npos) << r.log; // the first log is whole
    EXPECT_EQ(r.stderr_text.find("never"), std::string::npos);
}

TEST(WriteFailure, LogFlagOnFullDiskFailsTheExit) {
    // the log of the command line, written only at the end: the exit status still says so
    TempDir dir;
    std::ofstream(dir.path / "deck.in") << "print hello\n";
    const std::string command = std::string(GRANULA_BINARY) + " -in " + dir.file("deck.in") +
                                " -log /dev/full -screen none 2>" + dir.file("err.txt");
    const int status = std::system(command.c_str());
    ASSERT_TRUE(WIFEXITED(status));
    EXPECT_EQ(WEXITSTATUS(status), 1);
    const std::string err = test::read_text(dir.path / "err.txt");
    EXPECT_NE(err.find(std::string("Cannot write logfile '/dev/full': ") + full), std::string::npos)
        << err;
}

TEST(WriteFailure, PrintFileOnFullDisk) {
    for (const char* keyword : {"file", "append"}) {
        TempDir dir(keyword);
        const ChildRun r =
            run_child(dir, std::string("print first\nprint hello ") + keyword + " /dev/full\n");
        EXPECT_EQ(r.exit_status, 1) << keyword << ": " << r.stderr_text;
        EXPECT_NE(r.stderr_text.find(std::string("ERROR: deck.in:2: Cannot write print file "
                                                 "'/dev/full': ") +
                                     full),
                  std::string::npos)
            << r.stderr_text;
    }
}

TEST(WriteFailure, AveTimeFileOnFullDisk) {
    TempDir dir;
    const ChildRun r = run_child(dir, scene + "variable a equal step\n"
                                              "fix av all ave/time 1 1 1 v_a file /dev/full\n"
                                              "run 5\n");
    EXPECT_EQ(r.exit_status, 1) << r.stderr_text;
    EXPECT_NE(r.stderr_text.find(std::string("ERROR: deck.in:12: fix ave/time 'av': cannot "
                                             "write file '/dev/full': ") +
                                 full),
              std::string::npos)
        << r.stderr_text;
}

/// A tmpfs of 256 KiB mounted on a fresh directory for one test; unmounted at its end.
struct TinyDisk {
    TempDir dir{"tmpfs"};
    bool mounted = false;
    TinyDisk() { mounted = ::mount("tmpfs", dir.path.c_str(), "tmpfs", 0, "size=256k") == 0; }
    ~TinyDisk() {
        if (mounted) ::umount2(dir.path.c_str(), MNT_DETACH);
    }
    /// Takes every free byte left, so that the next write fails with ENOSPC.
    void fill() const {
        std::FILE* f = std::fopen(dir.file("filler").c_str(), "wb");
        ASSERT_NE(f, nullptr);
        const std::vector<char> block(4096, 'x');
        while (std::fwrite(block.data(), 1, block.size(), f) == block.size()) {
        }
        std::fclose(f);
        // a partial block may still fit
        std::FILE* g = std::fopen(dir.file("filler2").c_str(), "wb");
        if (g) {
            while (std::fputc('x', g) != EOF && std::fflush(g) == 0) {
            }
            std::fclose(g);
        }
    }
};

#define REQUIRE_TMPFS(disk)                                                                        \
    if (!(disk).mounted) GTEST_SKIP() << "cannot mount a tmpfs here (not root?): " << full

/// Writes `write_command FILE` once on a tiny disk, fills it, runs on and writes again: the
/// second write fails with the reason and the first file is left byte for byte.
void expect_kept_on_full_disk(const std::string& write_command, const std::string& name) {
    TinyDisk disk;
    REQUIRE_TMPFS(disk);
    const std::string file = disk.dir.file(name);
    Deck d;
    d.run(scene);
    ASSERT_EQ(d.error(write_command + " " + file), "no error");
    const std::string before = test::read_text(file);
    ASSERT_FALSE(before.empty());
    disk.fill();
    d.run("run 10");
    const std::string error = d.error(write_command + " " + file);
    EXPECT_NE(error.find("Cannot write '" + file + "'"), std::string::npos) << error;
    EXPECT_NE(error.find(full), std::string::npos) << error;
    EXPECT_EQ(test::read_text(file), before);
    EXPECT_FALSE(fs::exists(disk.dir.file("." + name + ".tmp")));
}

TEST(WriteFailure, WriteDataOnFullDiskKeepsThePreviousFile) {
    expect_kept_on_full_disk("write_data", "grains.data");
}

TEST(WriteFailure, WriteRestartOnFullDiskKeepsThePreviousFile) {
    expect_kept_on_full_disk("write_restart", "grains.restart");
}

TEST(WriteFailure, DumpOnFullDiskKeepsTheSeries) {
    TinyDisk disk;
    REQUIRE_TMPFS(disk);
    Deck d;
    d.run(scene);
    d.run("dump d all vtk 10 " + disk.dir.file("f.*.vtp") + "\ndump_modify d async no");
    ASSERT_EQ(d.error("run 10"), "no error");
    std::vector<std::pair<fs::path, std::string>> before;
    for (const auto& entry : fs::directory_iterator(disk.dir.path))
        before.emplace_back(entry.path(), test::read_text(entry.path()));
    ASSERT_GE(before.size(), 2u);
    disk.fill();
    const std::string error = d.error("run 10");
    EXPECT_NE(error.find("cannot write '" + disk.dir.file("f_grains.20.vtp") + "'"),
              std::string::npos)
        << error;
    EXPECT_NE(error.find(full), std::string::npos) << error;
    for (const auto& [path, text] : before) EXPECT_EQ(test::read_text(path), text) << path;
    EXPECT_FALSE(fs::exists(disk.dir.file("f_grains.20.vtp")));
    EXPECT_FALSE(fs::exists(disk.dir.file(".f_grains.20.vtp.tmp")));
}

} // namespace
} // namespace granula
