// Restart files (issue 8): continuing from a restart is bit-identical to the uninterrupted run
// for every integrator, with frictional clumps (springs), moving walls and fixes with state; bad
// files are refused with the reason and nothing is loaded; periodic checkpoints follow LAMMPS's
// naming; the same deck and seed give the same run.
#include "core/Binary.h"
#include "input/Interpreter.h"
#include "output/Output.h"
#include "restart/Restart.h"
#include "run/Simulation.h"
#include "styles/pair/clump.h"
#include "support/Deck.h"
#include "support/TempDir.h"

#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <unistd.h>
#include <zlib.h>

namespace granula {
namespace {

namespace fs = std::filesystem;
using test::TempDir;

using test::Deck;

/// Frictional trimers falling under gravity in a box: contacts, springs, wall contacts and
/// neighbour rebuilds all happen within a few thousand steps.
std::string falling_clumps(const std::string& integrator) {
    return "units si\n"
           "dimension 2\n"
           "region box block 0 0.02 0 0.02\n"
           "create_box box\n"
           "create_grains 40 shape clump alpha 0.3 radius 0.001 area_ratio 2 density 2600 seed 7\n"
           "pair_style clump\n"
           "pair_coeff * * kn 1e5 mu 0.5 damping 0.1\n"
           "timestep 2e-5\n"
           "fix move all " +
           integrator +
           "\n"
           "fix down all gravity 9.81 vector 0 -1\n"
           "velocity all set 0.05 0.02 omega 3\n"
           "thermo 0\n";
}

/// Number of grains whose state differs in any bit (0 when bit-identical).
int differing_grains(const Simulation& a, const Simulation& b) {
    if (a.grains.count() != b.grains.count()) return -1;
    int bad = 0;
    auto same = [](const void* p, const void* q, std::size_t n) {
        return std::memcmp(p, q, n) == 0;
    };
    for (std::size_t i = 0; i < a.grains.count(); ++i)
        if (!same(&a.grains.x[i], &b.grains.x[i], sizeof(Vec2)) ||
            !same(&a.grains.v[i], &b.grains.v[i], sizeof(Vec2)) ||
            !same(&a.grains.theta[i], &b.grains.theta[i], sizeof(double)) ||
            !same(&a.grains.omega[i], &b.grains.omega[i], sizeof(double)) ||
            !same(&a.grains.size[i], &b.grains.size[i], sizeof(double)))
            ++bad;
    for (int s = 0; s < 4; ++s)
        if (!same(&a.box.wall[s].position, &b.box.wall[s].position, sizeof(double))) ++bad;
    return bad;
}

/// 2N steps in one go vs N, write_restart, a fresh interpreter reading it, N more.
void expect_bit_identical_continuation(const std::string& scene, long long n,
                                       const std::string& name, bool springs = true) {
    TempDir dir(name);
    const std::string file = dir / "mid.restart";
    Deck whole;
    whole.run(scene);
    whole.run("run " + std::to_string(2 * n));

    {
        Deck first;
        first.run(scene);
        first.run("run " + std::to_string(n));
        first.run("write_restart " + file);
        auto* clump = dynamic_cast<ClumpPair*>(first.sim().pair.get());
        if (springs && clump) {
            EXPECT_GT(clump->spring_count(), 0u) << "no tangential spring at the restart step";
        }
    }
    Deck second;
    second.run("read_restart " + file);
    EXPECT_EQ(second.sim().step, n);
    second.run("run " + std::to_string(n));
    EXPECT_EQ(second.sim().step, 2 * n);
    EXPECT_EQ(differing_grains(whole.sim(), second.sim()), 0) << name;
}

TEST(Restart, BitIdenticalVerlet) {
    expect_bit_identical_continuation(falling_clumps("verlet"), 1500, "verlet");
}
TEST(Restart, BitIdenticalLeapfrog) {
    expect_bit_identical_continuation(falling_clumps("leapfrog"), 1500, "leapfrog");
}
TEST(Restart, BitIdenticalGear3) {
    expect_bit_identical_continuation(falling_clumps("gear3"), 1500, "gear3");
}

// Frictional hexagons (pair_style polygon/shadow, feature-keyed springs) falling in a box.
TEST(Restart, BitIdenticalPolygons) {
    std::string scene = falling_clumps("gear3");
    scene.replace(scene.find("shape clump alpha 0.3"), 21, "shape hexagon alpha 0.2");
    scene.replace(scene.find("pair_style clump"), 16, "pair_style polygon/shadow");
    expect_bit_identical_continuation(scene, 1500, "polygons", false);
}

// Walls driven by fixes with internal state: grains growing (expand) against servoed walls, and
// a biaxial test. The wall positions are compared too.
TEST(Restart, BitIdenticalExpandAndServo) {
    const std::string scene = "units si\n"
                              "dimension 2\n"
                              "region box block 0 0.02 0 0.02\n"
                              "create_box box\n"
                              "create_grains 40 shape clump alpha 0.2 radius 0.001 area_ratio 2 "
                              "density 2600 seed 3\n"
                              "pair_style clump\n"
                              "pair_coeff * * kn 1e5 mu 0.3 damping 0.2\n"
                              "timestep 2e-5\n"
                              "fix move all gear3\n"
                              "fix grow all expand rate 1 target 1e9\n"
                              "fix servo all servo/wall xhi yhi stress 50\n"
                              "thermo 0\n";
    expect_bit_identical_continuation(scene, 1200, "expand-servo", false);
}

TEST(Restart, BitIdenticalBiaxial) {
    const std::string scene = "units si\n"
                              "dimension 2\n"
                              "region box block 0 0.02 0 0.02\n"
                              "create_box box\n"
                              "create_grains 30 shape clump alpha 0.3 radius 0.001 area_ratio 2 "
                              "density 2600 seed 5\n"
                              "pair_style clump\n"
                              "pair_coeff * * kn 1e5 mu 0.5 damping 0.1\n"
                              "timestep 2e-5\n"
                              "fix move all verlet\n"
                              "fix load all biaxial rate 2 sigma3 20\n"
                              "thermo 0\n";
    expect_bit_identical_continuation(scene, 1200, "biaxial", false);
}

// The comparison above is sharp: recomputing the restart step's forces (what happens when the
// deck touches the state after read_restart) already changes the continuation.
TEST(Restart, ComparisonDetectsRecomputedForces) {
    TempDir dir("sensitivity");
    const std::string scene = falling_clumps("verlet");
    Deck whole;
    whole.run(scene);
    whole.run("run 3000");
    {
        Deck first;
        first.run(scene);
        first.run("run 1500");
        first.run("write_restart " + (dir / "mid.restart"));
    }
    Deck second;
    second.run("read_restart " + (dir / "mid.restart"));
    second.run("pair_coeff * * damping 0.1"); // same value, but the state was touched
    second.run("run 1500");
    EXPECT_GT(differing_grains(whole.sim(), second.sim()), 0);
}

// A fresh PROCESS continues the run: the binary runs 2N, and N + restart + N, in child processes.
int run_binary(const fs::path& dir, const std::string& deck) {
    const fs::path deck_file = dir / "deck.in";
    std::ofstream(deck_file) << deck;
    const std::string command = std::string("cd '") + dir.string() + "' && '" + GRANULA_BINARY +
                                "' -in deck.in -log none -screen none";
    return std::system(command.c_str());
}

TEST(Restart, BitIdenticalAcrossProcesses) {
    TempDir dir("process");
    const std::string scene = falling_clumps("gear3");
    ASSERT_EQ(run_binary(dir.path, scene + "run 2000\nwrite_restart whole.restart\n"), 0);
    ASSERT_EQ(run_binary(dir.path, scene + "run 1000\nwrite_restart mid.restart\n"), 0);
    ASSERT_EQ(run_binary(dir.path, "read_restart mid.restart\nrun 1000\nwrite_restart "
                                   "continued.restart\n"),
              0);
    Deck whole, continued;
    whole.run("read_restart " + (dir / "whole.restart"));
    continued.run("read_restart " + (dir / "continued.restart"));
    EXPECT_EQ(whole.sim().step, 2000);
    EXPECT_EQ(continued.sim().step, 2000);
    EXPECT_EQ(differing_grains(whole.sim(), continued.sim()), 0);
}

TEST(Restart, RestoresStylesAndScene) {
    TempDir dir("scene");
    Deck a;
    a.run(falling_clumps("gear3"));
    a.run("region low block 0 0.02 0 0.01\ngroup low region low\ngroup gone region low\n"
          "group gone delete\nneighbor 0.0002 bin\nrun 200\nwrite_restart " +
          (dir / "s.restart"));
    Deck b;
    b.run("read_restart " + (dir / "s.restart"));
    const Simulation& s = b.sim();
    EXPECT_EQ(s.pair_style, "clump");
    ASSERT_EQ(s.fixes.size(), 2u);
    EXPECT_EQ(s.fixes[0]->id(), "move");
    EXPECT_EQ(s.fixes[0]->style_name, "gear3");
    EXPECT_EQ(s.fixes[1]->style_name, "gravity");
    EXPECT_TRUE(s.groups.has("low"));
    EXPECT_FALSE(s.groups.has("gone"));
    EXPECT_EQ(s.groups.names(), a.sim().groups.names()); // the deleted group's hole too
    EXPECT_EQ(s.regions.count("low"), 1u);
    EXPECT_EQ(s.neighbors.settings.skin, a.sim().neighbors.settings.skin);
    EXPECT_EQ(s.dt, 2e-5);
    EXPECT_EQ(s.time, a.sim().time);
    EXPECT_EQ(s.grains.mask, a.sim().grains.mask);
    // pair_coeff after read_restart changes only what it names (the study's biaxial deck)
    b.run("pair_coeff * * mu 0.1");
    const auto& c = dynamic_cast<ClumpPair&>(*b.sim().pair).coefficients();
    EXPECT_EQ(c.grain.mu, 0.1);
    EXPECT_EQ(c.grain.kn, 1e5);
    EXPECT_EQ(c.grain.zeta, 0.1);
    // and the restored fix can be removed as any other
    b.run("unfix down");
    EXPECT_EQ(b.sim().fixes.size(), 1u);
    // a second read_restart into a scene is refused
    EXPECT_NE(b.error("read_restart " + (dir / "s.restart")).find("empty scene"),
              std::string::npos);
}

// --- refusing bad files ------------------------------------------------------------------------

std::vector<char> sample_restart(Deck& deck) {
    deck.run(falling_clumps("gear3"));
    deck.run("run 300");
    return restart::encode(deck.sim());
}

/// The error decoding `bytes` into a fresh scene gives; the scene must stay empty.
std::string refusal(const std::vector<char>& bytes) {
    Output out;
    out.set_screen("none");
    Simulation sim(out);
    try {
        restart::decode(sim, bytes, "f.restart");
    } catch (const InputError& e) {
        EXPECT_FALSE(sim.box.defined);
        EXPECT_EQ(sim.grains.count(), 0u);
        EXPECT_EQ(sim.shapes.count(), 0u);
        EXPECT_FALSE(sim.pair);
        EXPECT_TRUE(sim.fixes.empty());
        EXPECT_EQ(sim.step, 0);
        return e.what();
    }
    return "accepted";
}

bool contains(const std::string& text, const std::string& word) {
    return text.find(word) != std::string::npos;
}

TEST(RestartFile, TruncatedAtEveryTenth) {
    Deck deck;
    const std::vector<char> bytes = sample_restart(deck);
    ASSERT_GT(bytes.size(), 1000u);
    EXPECT_TRUE(contains(refusal({}), "empty"));
    for (int k = 1; k <= 9; ++k) {
        const std::vector<char> cut(bytes.begin(), bytes.begin() + bytes.size() * k / 10);
        const std::string e = refusal(cut);
        EXPECT_TRUE(contains(e, "truncated")) << k << "/10: " << e;
    }
    EXPECT_TRUE(contains(refusal({bytes.begin(), bytes.end() - 1}), "truncated"));
    EXPECT_EQ(refusal(bytes), "accepted");
}

TEST(RestartFile, FlippedBytesAreCorruption) {
    Deck deck;
    const std::vector<char> bytes = sample_restart(deck);
    auto flipped = [&](std::size_t at) {
        std::vector<char> b = bytes;
        b[at] = static_cast<char>(b[at] ^ 0x10);
        return refusal(b);
    };
    EXPECT_TRUE(contains(flipped(1), "not a Granula restart file"));
    for (std::size_t at : {8, 16, 24, 32, 36, 43}) // version, lengths, checksums in the header
        EXPECT_TRUE(contains(flipped(at), "corrupted")) << at << ": " << flipped(at);
    for (int k = 1; k <= 9; ++k) {
        const std::size_t at = 44 + (bytes.size() - 44) * k / 10;
        EXPECT_TRUE(contains(flipped(at), "corrupted")) << at << ": " << flipped(at);
    }
    std::vector<char> longer = bytes;
    longer.push_back('x');
    EXPECT_TRUE(contains(refusal(longer), "corrupted"));
}

std::uint32_t crc(const char* p, std::size_t n) {
    return static_cast<std::uint32_t>(
        crc32(crc32(0L, Z_NULL, 0), reinterpret_cast<const Bytef*>(p), static_cast<uInt>(n)));
}

TEST(RestartFile, WrongVersionAndNotARestartFile) {
    Deck deck;
    std::vector<char> bytes = sample_restart(deck);
    const std::uint32_t version = 99;
    std::memcpy(bytes.data() + 8, &version, 4);
    const std::uint32_t header = crc(bytes.data(), 40);
    std::memcpy(bytes.data() + 40, &header, 4);
    const std::string e = refusal(bytes);
    EXPECT_TRUE(contains(e, "format version 99")) << e;
    EXPECT_TRUE(contains(e, "version " + std::to_string(restart::format_version))) << e;

    const std::string deck_text = "units si\nregion box block 0 1 0 1\n";
    EXPECT_TRUE(
        contains(refusal({deck_text.begin(), deck_text.end()}), "not a Granula restart file"));
    Deck reader;
    EXPECT_TRUE(contains(reader.error("read_restart /nonexistent/x.restart"), "Cannot open"));
}

// A file whose checksums are right but whose state is cut short (a bug in another build, say):
// the load fails on the scratch scene and the real one stays empty.
TEST(RestartFile, InconsistentStateLoadsNothing) {
    Deck deck;
    const std::vector<char> good = sample_restart(deck);
    std::uint64_t payload_size = 0, packed_size = 0;
    std::memcpy(&payload_size, good.data() + 16, 8);
    std::memcpy(&packed_size, good.data() + 24, 8);
    std::vector<char> payload(payload_size);
    uLongf size = static_cast<uLongf>(payload_size);
    ASSERT_EQ(uncompress(reinterpret_cast<Bytef*>(payload.data()), &size,
                         reinterpret_cast<const Bytef*>(good.data() + 44),
                         static_cast<uLong>(packed_size)),
              Z_OK);
    for (std::size_t keep : {payload.size() - 3, payload.size() / 2, payload.size() / 5}) {
        std::vector<char> cut(payload.begin(), payload.begin() + keep);
        uLongf packed_len = compressBound(static_cast<uLong>(cut.size()));
        std::vector<char> packed(packed_len);
        ASSERT_EQ(compress(reinterpret_cast<Bytef*>(packed.data()), &packed_len,
                           reinterpret_cast<const Bytef*>(cut.data()),
                           static_cast<uLong>(cut.size())),
                  Z_OK);
        packed.resize(packed_len);
        std::vector<char> file(good.begin(), good.begin() + 44);
        const std::uint64_t n1 = cut.size(), n2 = packed.size();
        const std::uint32_t c1 = crc(packed.data(), packed.size()),
                            c2 = crc(cut.data(), cut.size());
        std::memcpy(file.data() + 16, &n1, 8);
        std::memcpy(file.data() + 24, &n2, 8);
        std::memcpy(file.data() + 32, &c1, 4);
        std::memcpy(file.data() + 36, &c2, 4);
        const std::uint32_t header = crc(file.data(), 40);
        std::memcpy(file.data() + 40, &header, 4);
        file.insert(file.end(), packed.begin(), packed.end());
        const std::string e = refusal(file);
        EXPECT_TRUE(contains(e, "inconsistent")) << keep << ": " << e;
    }
}

// --- periodic checkpoints ----------------------------------------------------------------------

TEST(RestartCommand, PeriodicFileNames) {
    TempDir dir("periodic");
    Deck d;
    d.run(falling_clumps("verlet"));
    d.run("restart 100 " + (dir / "a.restart") + " " + (dir / "b.restart"));
    d.run("run 300");
    Deck a, b;
    a.run("read_restart " + (dir / "a.restart"));
    b.run("read_restart " + (dir / "b.restart"));
    EXPECT_EQ(a.sim().step, 300); // 100 -> a, 200 -> b, 300 -> a
    EXPECT_EQ(b.sim().step, 200);

    d.run("restart 150 " + (dir / "ck.*.restart"));
    d.run("run 300");
    EXPECT_TRUE(fs::exists(dir / "ck.450.restart"));
    EXPECT_TRUE(fs::exists(dir / "ck.600.restart"));
    d.run("restart 600 " + (dir / "root"));
    d.run("run 600");
    EXPECT_TRUE(fs::exists(dir / "root.1200")); // LAMMPS appends the step without '*'
    d.run("restart 0");
    d.run("run 600");
    EXPECT_FALSE(fs::exists(dir / "root.1800"));
    d.run("write_restart " + (dir / "w.*"));
    EXPECT_TRUE(fs::exists(dir / "w.1800"));
    EXPECT_TRUE(contains(d.error("restart -1 x"), "'-1'"));
    EXPECT_TRUE(contains(d.error("restart 10"), "restart N FILE"));
    EXPECT_TRUE(contains(d.error("restart ten x"), "'ten'"));
    EXPECT_TRUE(contains(d.error("write_restart a b"), "'b'"));
    // no temporary file is left behind by the atomic writes
    for (const auto& entry : fs::directory_iterator(dir.path))
        EXPECT_FALSE(contains(entry.path().filename().string(), ".tmp")) << entry.path().string();
}

// --- reproducibility ---------------------------------------------------------------------------

TEST(Reproducibility, SameDeckSameSeedSameRun) {
    Deck a, b, c;
    a.run(falling_clumps("gear3") + "run 1500");
    b.run(falling_clumps("gear3") + "run 1500");
    EXPECT_EQ(differing_grains(a.sim(), b.sim()), 0);
    std::string other = falling_clumps("gear3");
    other.replace(other.find("seed 7"), 6, "seed 8");
    c.run(other + "run 1500");
    EXPECT_EQ(differing_grains(a.sim(), c.sim()), static_cast<int>(a.sim().grains.count()));
}

} // namespace
} // namespace granula
