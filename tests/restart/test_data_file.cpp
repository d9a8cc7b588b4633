// write_data / read_data: a text snapshot that reads back to the same grains, and errors that
// name the line and the word.
#include "input/Interpreter.h"
#include "output/Output.h"
#include "run/Simulation.h"
#include "support/Deck.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <memory>
#include <unistd.h>

namespace granula {
namespace {

namespace fs = std::filesystem;

using test::Deck;

fs::path scratch(const std::string& name) {
    const fs::path dir =
        fs::temp_directory_path() / ("granula-data-" + std::to_string(::getpid()) + "-" + name);
    fs::remove_all(dir);
    fs::create_directories(dir);
    return dir;
}

TEST(DataFile, RoundTrip) {
    const fs::path dir = scratch("roundtrip");
    const std::string file = (dir / "sample.data").string();
    Deck a;
    a.run("units si");
    a.run("region box block -0.01 0.03 0 0.02");
    a.run("create_box box walls xlo ylo yhi");
    a.run("create_grains 12 shape clump alpha 0.3 radius 0.001 area_ratio 2 density 2600 seed 3");
    a.run("create_grains 12 shape hexagon alpha 0.2 radius 0.001 area_ratio 2 density 2000 "
          "seed 4");
    a.run("create_grains single 0.025 0.015 shape disc size 0.0007 density 1500");
    a.run("velocity all set 0.1 -0.2 omega 3");
    a.run("set grain 3 mu 0.1");
    a.run("write_data " + file);

    Deck b;
    b.run("units si");
    b.run("read_data " + file);
    const Simulation &s = a.sim(), &t = b.sim();
    ASSERT_EQ(t.grains.count(), s.grains.count());
    ASSERT_EQ(t.shapes.count(), s.shapes.count());
    for (std::size_t i = 0; i < s.grains.count(); ++i) {
        EXPECT_EQ(t.grains.x[i].x, s.grains.x[i].x);
        EXPECT_EQ(t.grains.x[i].y, s.grains.x[i].y);
        EXPECT_EQ(t.grains.v[i].x, s.grains.v[i].x);
        EXPECT_EQ(t.grains.v[i].y, s.grains.v[i].y);
        EXPECT_EQ(t.grains.theta[i], s.grains.theta[i]);
        EXPECT_EQ(t.grains.omega[i], s.grains.omega[i]);
        EXPECT_EQ(t.grains.size[i], s.grains.size[i]);
        EXPECT_EQ(t.grains.density[i], s.grains.density[i]);
        EXPECT_EQ(t.grains.tag[i], s.grains.tag[i]);
        EXPECT_EQ(t.grains.shape[i], s.grains.shape[i]);
        EXPECT_EQ(t.grains.mu[i], s.grains.mu[i]);
        EXPECT_NEAR(t.grains.mass[i], s.grains.mass[i], 1e-12 * s.grains.mass[i]);
        EXPECT_NEAR(t.grains.inertia[i], s.grains.inertia[i], 1e-12 * s.grains.inertia[i]);
    }
    for (std::size_t k = 0; k < s.shapes.count(); ++k) {
        EXPECT_EQ(t.shapes[k].name, s.shapes[k].name);
        EXPECT_EQ(t.shapes[k].kind, s.shapes[k].kind);
        EXPECT_NEAR(t.shapes[k].area, s.shapes[k].area, 1e-12);
        EXPECT_NEAR(t.shapes[k].polar_moment, s.shapes[k].polar_moment, 1e-12);
        EXPECT_NEAR(t.shapes[k].bounding_radius, s.shapes[k].bounding_radius, 1e-12);
    }
    for (int w = 0; w < 4; ++w) {
        EXPECT_EQ(t.box.wall[w].position, s.box.wall[w].position);
        EXPECT_EQ(t.box.wall[w].exists, s.box.wall[w].exists);
    }
    EXPECT_FALSE(t.box.wall[xhi].exists);
    EXPECT_TRUE(t.box.defined);
    fs::remove_all(dir);
}

TEST(DataFile, Errors) {
    const fs::path dir = scratch("errors");
    auto write = [&](const std::string& name, const std::string& text) {
        std::ofstream((dir / name).string()) << text;
        return (dir / name).string();
    };
    const std::string header = "1 grains\n1 shapes\n0 1 xlo xhi\n0 1 ylo yhi\n\nShapes\n\n"
                               "1 disc disc 0 1\n0 0 1\n\n";
    const std::string good = header + "Grains\n\n1 1 0.1 2000 0.5 0.5 0 -1\n";
    Deck ok;
    ok.run("read_data " + write("good.data", good));
    EXPECT_EQ(ok.sim().grains.count(), 1u);
    EXPECT_NE(ok.error("read_data " + write("again.data", good)).find("empty scene"),
              std::string::npos);

    struct Case {
        std::string text, expected;
    };
    const Case cases[] = {
        {header + "Grains\n\n1 1 0.1 2000 0.5 zero 0 -1\n", "'zero'"},
        {header + "Grains\n\n1 2 0.1 2000 0.5 0.5 0 -1\n", "shape id '2'"},
        {header + "Grains\n\n1 1 -0.1 2000 0.5 0.5 0 -1\n", "positive"},
        {header + "Grains\n\n1 1 0.1 2000 0.5 0.5 0\n", "line 13"},
        {"1 grains\n1 shapes\n0 1 xlo xhi\n0 1 ylo yhi\nwalls top\n", "'top'"},
        {"1 grains\n1 shapes\n0 1 xlo xhi\n", "header needs"},
        {"1 beans\n", "'1'"},
        {header, "Grains section is missing"},
        {"1 grains\n1 shapes\n0 1 xlo xhi\n0 1 ylo yhi\nShapes\n1 s polygon 0 3\n0 0\n1 0\n2 "
         "0\nGrains\n1 1 0.1 2000 0.5 0.5 0 -1\n",
         "shape 's'"},
    };
    for (const Case& c : cases) {
        Deck d;
        const std::string e = d.error("read_data " + write("bad.data", c.text));
        EXPECT_NE(e.find(c.expected), std::string::npos) << e;
        EXPECT_FALSE(d.sim().box.defined) << c.expected;
        EXPECT_EQ(d.sim().grains.count(), 0u);
        EXPECT_EQ(d.sim().shapes.count(), 0u);
    }
    Deck d;
    EXPECT_NE(d.error("read_data /nonexistent/x.data").find("Cannot open"), std::string::npos);
    fs::remove_all(dir);
}

} // namespace
} // namespace granula
