// compute orientation: contact normal histograms over [0, pi) per contact group, the files it
// writes and tools/orientation_ratio.py's ratio of two of them.
#include "support/Scene.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>

namespace granula::test {
namespace {

std::string read(const std::filesystem::path& p) {
    std::ifstream in(p);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

struct Table {
    Scene s;
    Table() {
        s.box(-100, 100, -100, 100, false);
        for (int k = 0; k < 3; ++k) s.disc({3.0 * k, 0}, 1.0);
    }
    void point(int i, int j, double degrees, ContactType type, std::uint32_t feature = 0) {
        ContactPoint p;
        p.i = i;
        p.j = j;
        p.type = type;
        p.feature = feature;
        p.fn = 1.0;
        const double a = degrees * std::numbers::pi / 180;
        p.n = {std::cos(a), std::sin(a)};
        s.sim.contacts.points.push_back(p);
        s.sim.contacts.step = s.sim.step;
    }
    // Pair 0-1: one corner-edge point at 10 deg; pair 1-2: edge-edge, points at 100 and 90 deg;
    // pair 0-2: corner-edge at -10 deg (= 170 deg); a wall point at 45 deg (not counted).
    void fill() {
        point(0, 1, 10, ContactType::corner_edge);
        point(1, 2, 100, ContactType::edge_edge, 0);
        point(1, 2, 90, ContactType::edge_edge, 1);
        point(0, 2, -10, ContactType::corner_edge);
        point(0, -1, 45, ContactType::corner_edge);
    }
    Compute& add(const std::string& args, const std::string& id = "o") {
        s.sim.add_compute(ComputeRegistry::instance().get("orientation", "compute style")(
            s.sim, id, "all", words(args)));
        return *s.sim.find_compute(id);
    }
};

std::vector<double> elements(Compute& c) {
    return std::vector<double>(c.vector_values().begin(), c.vector_values().end());
}

TEST(ComputeOrientation, HistogramPerGroupFoldedOntoHalfTurn) {
    // 4 bins of 45 deg: 10 -> bin 1, 90 and 100 -> bin 3, 170 -> bin 4.
    Table t;
    t.fill();
    Compute& c = t.add("4");
    EXPECT_EQ(elements(c), (std::vector<double>{1, 0, 2, 1,    // all
                                                1, 0, 0, 1,    // CE
                                                0, 0, 2, 0,    // EE
                                                1, 0, 0, 1,    // SC
                                                0, 0, 2, 0})); // CC
    EXPECT_EQ(c.scalar(), 4.0);
    // One count per neighbour contact, along the sum of its normals (95 deg -> bin 3).
    Compute& pairs = t.add("4 count pairs", "p");
    EXPECT_EQ(std::vector<double>(pairs.vector_values().begin(), pairs.vector_values().begin() + 4),
              (std::vector<double>{1, 0, 1, 1}));
    EXPECT_EQ(pairs.scalar(), 3.0);
}

TEST(ComputeOrientation, WritesOneFilePerStepAndTheToolTakesTheRatio) {
    const auto dir = std::filesystem::temp_directory_path() / "granula_orientation_test";
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    Table t;
    t.fill();
    Compute& c = t.add("4 file " + (dir / "o.*.txt").string());
    c.scalar();
    EXPECT_EQ(read(dir / "o.0.txt"),
              "# compute orientation o step 0: 4 bins over [0, 180) degrees, count points\n"
              "# bin theta_lo theta_hi all CE EE SC CC\n"
              "1 0 45 1 1 0 1 0\n"
              "2 45 90 0 0 0 0 0\n"
              "3 90 135 2 0 2 0 2\n"
              "4 135 180 1 1 0 1 0\n");
    // State b, step 7: two more points at 20 deg and one at 120 deg.
    t.s.sim.step = 7;
    t.point(0, 1, 20, ContactType::edge_edge, 1);
    t.point(0, 1, 22, ContactType::edge_edge, 2);
    t.point(1, 2, 120, ContactType::edge_edge, 2);
    ++t.s.sim.serial;
    c.scalar();
    ASSERT_TRUE(std::filesystem::exists(dir / "o.7.txt"));
    // P(theta) = N_b / N_a for all contacts: 3/1, nan, 3/2, 1/1.
    if (std::system("/usr/bin/python3 -c 'import numpy' 2>/dev/null") != 0)
        GTEST_SKIP() << "python3 with numpy is not installed";
    const std::string cmd = std::string("/usr/bin/python3 ") + GRANULA_SOURCE_DIR +
                            "/tools/orientation_ratio.py " + (dir / "o.0.txt").string() + " " +
                            (dir / "o.7.txt").string() + " --out " + (dir / "r.txt").string();
    ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
    const std::string r = read(dir / "r.txt");
    EXPECT_NE(r.find("1 0 45 1 3 3\n2 45 90 0 0 nan\n3 90 135 2 3 1.5\n4 135 180 1 1 1\n"),
              std::string::npos)
        << r;
    std::filesystem::remove_all(dir);
}

TEST(ComputeOrientation, RejectsBadArguments) {
    Table t;
    EXPECT_THROW(t.add(""), InputError);
    EXPECT_THROW(t.add("0"), InputError);
    EXPECT_THROW(t.add("x"), InputError);
    EXPECT_THROW(t.add("4 file nostar.txt"), InputError);
    EXPECT_THROW(t.add("4 count some"), InputError);
    EXPECT_THROW(t.add("4 bogus 1"), InputError);
    EXPECT_THROW(t.add("4 file"), InputError);
}

} // namespace
} // namespace granula::test
