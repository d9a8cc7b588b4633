// dump vtk's background writer (dump_modify async, default yes): the same bytes as writing on the
// main thread; every run, undump and clear leave whole files and collections listing only whole
// files; a writer's failure surfaces on the main thread as a RunError (and as the exit status of
// the program); SIGTERM during a run of frequent dumps leaves a series that reads back whole.
#include "input/Interpreter.h"
#include "output/Output.h"
#include "run/Simulation.h"
#include "styles/dump/vtk.h"
#include "support/ChildProcess.h"
#include "support/Deck.h"
#include "support/Scene.h"
#include "support/TempDir.h"
#include "support/VtkFiles.h"

#include <gtest/gtest.h>

#include <vtkCellArray.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>
#include <vtkXMLDataElement.h>
#include <vtkXMLDataParser.h>
#include <vtkXMLPolyDataReader.h>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

namespace granula::test {
namespace {

namespace fs = std::filesystem;

/// The files listed by a collection, in order, as paths; fails the test when it does not parse.
std::vector<fs::path> listed_files(const fs::path& pvd, std::vector<double>* times = nullptr) {
    auto parser = vtkSmartPointer<vtkXMLDataParser>::New();
    parser->SetFileName(pvd.c_str());
    EXPECT_EQ(parser->Parse(), 1) << pvd;
    std::vector<fs::path> files;
    vtkXMLDataElement* root = parser->GetRootElement();
    vtkXMLDataElement* collection = root ? root->FindNestedElementWithName("Collection") : nullptr;
    EXPECT_NE(collection, nullptr) << pvd;
    if (!collection) return files;
    for (int k = 0; k < collection->GetNumberOfNestedElements(); ++k) {
        vtkXMLDataElement* e = collection->GetNestedElement(k);
        files.push_back(pvd.parent_path() / e->GetAttribute("file"));
        double t = 0;
        e->GetScalarAttribute("timestep", t);
        if (times) times->push_back(t);
    }
    return files;
}

/// Cells of a snapshot read back by VTK's reader; -1 when it does not read.
vtkIdType cells_read_back(const fs::path& file) {
    auto reader = vtkSmartPointer<vtkXMLPolyDataReader>::New();
    reader->SetFileName(file.c_str());
    reader->Update();
    if (reader->GetErrorCode() != 0 || !reader->GetOutput()) return -1;
    return reader->GetOutput()->GetNumberOfCells();
}

/// No temporary (dot) file left in dir.
void expect_no_temporary(const fs::path& dir) {
    for (const auto& e : fs::directory_iterator(dir))
        EXPECT_NE(e.path().filename().string().front(), '.') << "left: " << e.path();
}

/// 40 trimers falling on the floor (dt well below sqrt(m_min/k_n) ~ 2e-4 s).
const std::string falling_trimers = "units si\n"
                                    "region box block 0 0.02 0 0.02\n"
                                    "create_box box\n"
                                    "create_grains 40 shape clump alpha 0.3 radius 0.001 "
                                    "area_ratio 2 density 2600 seed 7\n"
                                    "pair_style clump\n"
                                    "pair_coeff * * kn 1e5 mu 0.5 damping 0.1\n"
                                    "timestep 2e-5\n"
                                    "fix move all verlet\n"
                                    "fix down all gravity 9.81 vector 0 -1\n"
                                    "thermo 0\n";

TEST(VtkDumpAsync, SameBytesAsWritingOnTheMainThread) {
    TempDir dir;
    Scene s;
    s.box(0, 10, 0, 10);
    s.pair("kn 1e6 mu 0.5 damping 0.1");
    s.disc({3.0, 0.95 + 1.9}, 1.0);
    s.disc({3.0, 0.95}, 1.0, 1.0, {0.1, 0.0}, 0.5);
    s.grain(s.sim.shapes.add_trimer("trimer", 0.3), {7.0, 5.0}, 1.0, 0.4);
    s.integrator("verlet");
    s.dt(1e-4);
    // Both dumps see the same state at the same steps; the background one is still writing
    // while the other builds and writes on this thread.
    VtkDump& background = add_vtk_dump(s, "a", "1 " + dir.file("async/run.*.vtp") + " async yes");
    VtkDump& foreground = add_vtk_dump(s, "s", "1 " + dir.file("sync/run.*.vtp") + " async no");
    s.setup();
    for (int k = 0; k < 4; ++k) {
        if (k > 0) s.step(15);
        background.write();
        foreground.write();
    }
    background.finish();
    std::map<std::string, std::string> sync_files;
    for (const auto& e : fs::directory_iterator(dir.path / "sync"))
        sync_files[e.path().filename().string()] = bytes_of(e.path());
    EXPECT_EQ(sync_files.size(), 4u * 3 + 3); // grains, contacts, walls, and their collections
    std::size_t compared = 0;
    for (const auto& e : fs::directory_iterator(dir.path / "async")) {
        const std::string name = e.path().filename().string();
        ASSERT_TRUE(sync_files.count(name)) << name;
        EXPECT_TRUE(bytes_of(e.path()) == sync_files[name]) << name << " differs";
        ++compared;
    }
    EXPECT_EQ(compared, sync_files.size());
}

TEST(VtkDumpAsync, RunsUndumpAndClearLeaveWholeFilesAndCompleteCollections) {
    TempDir dir;
    Deck deck;
    // 5000 chords per circle: a snapshot of ~0.5 M points takes the writer long enough that a
    // check right after `run 0` would see missing or partial files if the run did not wait.
    deck.run(falling_trimers + "dump d all vtk 10 " + dir.file("out/run.*.vtp") +
             " segments 5000\n"
             "run 0\n");
    const fs::path out = dir.path / "out";
    // `snapshots` listed every 10 steps from `first`, each whole.
    auto check = [&](std::size_t snapshots, long long first, const char* when) {
        SCOPED_TRACE(when);
        for (const char* block : {"grains", "contacts", "walls"}) {
            std::vector<double> times;
            const auto files = listed_files(out / (std::string("run_") + block + ".pvd"), &times);
            ASSERT_EQ(files.size(), snapshots) << block;
            for (std::size_t k = 0; k < files.size(); ++k) {
                EXPECT_NEAR(times[k],
                            static_cast<double>(first + 10 * static_cast<long long>(k)) * 2e-5,
                            1e-12);
                const vtkIdType cells = cells_read_back(files[k]);
                const vtkIdType expected = std::string(block) == "grains"  ? 40
                                           : std::string(block) == "walls" ? 4
                                                                           : cells;
                EXPECT_EQ(cells, expected) << files[k];
                EXPECT_GE(cells, 0) << files[k];
            }
        }
        expect_no_temporary(out);
    };
    check(1, 0, "after run 0");
    deck.run("dump_modify d segments 64\nrun 50\n"); // steps 10 ... 50, lighter
    check(6, 0, "after run 50");
    deck.run("run 25\n"); // 60, 70
    check(8, 0, "after run 25");
    deck.run("write_restart " + dir.file("state.restart") + "\nundump d\n");
    check(8, 0, "after write_restart and undump");
    deck.run("dump e all vtk 10 " + dir.file("out/run.*.vtp") +
             " segments 5000\nrun 20\nclear\n"); // a new series under the same names: 80, 90
    check(2, 80, "after a second dump, a run and clear");
}

TEST(VtkDumpAsync, WriterFailureIsARunErrorOnTheMainThread) {
    TempDir dir;
    Scene s;
    s.box(0, 10, 0, 10);
    s.pair("kn 1e6 mu 0.5 damping 0.1");
    s.disc({3.0, 0.95}, 1.0);
    s.integrator("verlet");
    s.dt(1e-4);
    const fs::path blocked = dir.path / "blocked";
    VtkDump& dump = add_vtk_dump(s, "d", "1 " + (blocked / "run.*.vtp").string());
    s.setup();
    dump.write();
    dump.finish();
    ASSERT_TRUE(fs::exists(blocked / "run_grains.0.vtp"));
    // The directory vanishes and a file takes its name: no snapshot can be written there.
    fs::remove_all(blocked);
    std::ofstream(blocked) << "not a directory\n";
    auto expect_message = [&](const std::string& m, long long step) {
        EXPECT_NE(m.find("dump d: the snapshot of step " + std::to_string(step)), std::string::npos)
            << m;
        EXPECT_NE(m.find(blocked.string()), std::string::npos) << m;
    };
    s.step(3);
    EXPECT_NO_THROW(dump.write()); // the writer thread meets the error ...
    try {
        dump.finish(); // ... and it is thrown here, on the main thread
        ADD_FAILURE() << "no error";
    } catch (const RunError& e) {
        expect_message(e.what(), 3);
    }
    EXPECT_NO_THROW(dump.finish()); // reported once
    // At the next dump at the latest.
    dump.write();
    s.step(1);
    try {
        dump.write();
        ADD_FAILURE() << "no error";
    } catch (const RunError& e) {
        expect_message(e.what(), 3);
    }
    // Synchronous writing reports the same error at once.
    dump.modify(words("async no"));
    s.step(1);
    try {
        dump.write();
        ADD_FAILURE() << "no error";
    } catch (const RunError& e) {
        expect_message(e.what(), 5);
    }
    // The collections still list only the one snapshot that was written.
    EXPECT_EQ(dump.collection(VtkDump::grains_block).entries().size(), 1u);
}

TEST(VtkDumpAsync, WriterFailureEndsTheRunWithAnError) {
    TempDir dir;
    std::ofstream(dir.path / "blocked") << "not a directory\n";
    Deck deck;
    deck.run(falling_trimers + "dump d all vtk 10 " + dir.file("blocked/run.*.vtp") + "\n");
    // The step-0 snapshot fails in the writer; the dump of step 10 reports it.
    const std::string e = deck.error("run 100");
    EXPECT_NE(e.find("dump d: the snapshot of step 0 was not written"), std::string::npos) << e;
    EXPECT_EQ(deck.sim().step, 10);
    // Failing on the last snapshot of a run: the end of the run reports it.
    Deck last;
    last.run(falling_trimers + "dump d all vtk 10 " + dir.file("blocked/run.*.vtp") + "\n");
    const std::string at_end = last.error("run 5");
    EXPECT_NE(at_end.find("dump d: the snapshot of step 0 was not written"), std::string::npos)
        << at_end;
    EXPECT_EQ(last.sim().step, 5);
}

TEST(VtkDumpAsync, WriterFailureGivesANonZeroExitStatus) {
    TempDir dir;
    std::ofstream(dir.path / "blocked") << "not a directory\n";
    const pid_t pid =
        start_granula(dir.path, falling_trimers + "dump d all vtk 10 blocked/run.*.vtp\nrun 100\n");
    ASSERT_GT(pid, 0);
    const int status = wait_status(pid, 120);
    ASSERT_NE(status, -1);
    ASSERT_TRUE(WIFEXITED(status));
    EXPECT_EQ(WEXITSTATUS(status), 1);
    const std::string log = bytes_of(dir.path / "log.txt");
    EXPECT_NE(log.find("ERROR: deck.in:12: dump d: the snapshot of step 0 was not written"),
              std::string::npos)
        << log;
}

TEST(VtkDumpAsync, SigtermDuringFrequentDumpsLeavesAWholeSeries) {
    TempDir dir;
    // A snapshot every 5 steps, heavy enough (2000 chords per circle) that one is usually being
    // written when the signal comes.
    const pid_t pid =
        start_granula(dir.path, falling_trimers + "dump d all vtk 5 out/run.*.vtp segments 2000\n"
                                                  "run 1000000000\n");
    ASSERT_GT(pid, 0);
    const fs::path pvd = dir.path / "out" / "run_grains.pvd";
    const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    while (!fs::exists(pvd) && std::chrono::steady_clock::now() < end)
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
    ASSERT_TRUE(fs::exists(pvd)) << bytes_of(dir.path / "log.txt");
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    kill(pid, SIGTERM);
    const int status = wait_status(pid, 120);
    ASSERT_NE(status, -1) << "the child did not stop";
    ASSERT_TRUE(WIFEXITED(status)) << "killed by the signal instead of stopping cleanly";
    EXPECT_NE(WEXITSTATUS(status), 0);
    const std::string log = bytes_of(dir.path / "log.txt");
    const std::string marker = "Interrupted by SIGTERM at step ";
    const auto at = log.find(marker);
    ASSERT_NE(at, std::string::npos) << log;
    const long long stopped = std::stoll(log.substr(at + marker.size()));
    for (const char* block : {"grains", "contacts", "walls"}) {
        const auto files = listed_files(dir.path / "out" / (std::string("run_") + block + ".pvd"));
        // Every snapshot up to the stop, the one in flight included, is listed and whole.
        ASSERT_EQ(files.size(), static_cast<std::size_t>(stopped / 5 + 1)) << block;
        for (const auto& f : files) EXPECT_GE(cells_read_back(f), 0) << f;
    }
    expect_no_temporary(dir.path / "out");
}

} // namespace
} // namespace granula::test
