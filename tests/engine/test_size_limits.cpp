// Issue 29: requests too large for memory get a clear error naming what is too large and why,
// before any allocation, instead of std::bad_alloc or a library's internal message.
#include "support/Deck.h"
#include "support/TempDir.h"

#include <gtest/gtest.h>

#include <string>

namespace granula {
namespace {

using test::Deck;

const char* box = "units si\nregion box block 0 0.02 0 0.02\ncreate_box box\n";

TEST(SizeLimits, CreateGrainsBeyondTheGrainIdRange) {
    Deck d;
    d.run(box);
    const std::string e = d.error("create_grains 2147483648 shape disc radius 0.001 seed 1");
    EXPECT_NE(e.find("too many grains"), std::string::npos) << e;
    EXPECT_NE(e.find("2147483647"), std::string::npos) << e;
    EXPECT_EQ(d.sim().grains.count(), 0u);
}

TEST(SizeLimits, CreateGrainsMoreThanTheRegionHolds) {
    Deck d;
    d.run(box);
    const std::string e = d.error("create_grains 1000000000 shape disc radius 0.001 seed 1");
    EXPECT_NE(e.find("too many grains for the region"), std::string::npos) << e;
    EXPECT_EQ(d.error("create_grains 1000000000000 shape disc radius 0.001 seed 1")
                  .find("too many grains"),
              0u + std::string("create_grains 1000000000000: ").size());
}

TEST(SizeLimits, TinyGrainsInALargeBoxNeedNoHugeGrid) {
    Deck d;
    d.run("units si\nregion box block 0 1 0 1\ncreate_box box\n"
          "create_grains 10 shape disc radius 1e-6 density 2600 seed 1\n"
          "pair_style clump\npair_coeff * * kn 1e5 mu 0.5\ntimestep 1e-9\n"
          "fix move all verlet\nthermo 0\n");
    EXPECT_EQ(d.sim().grains.count(), 10u);
    EXPECT_EQ(d.error("run 10"), "no error");
}

TEST(SizeLimits, ReadRestartOfADirectory) {
    test::TempDir dir;
    Deck d;
    const std::string e = d.error("read_restart " + dir.path.string());
    EXPECT_NE(e.find("Cannot read restart file '" + dir.path.string() + "': it is a directory"),
              std::string::npos)
        << e;
}

TEST(SizeLimits, ReadDataOfADirectory) {
    test::TempDir dir;
    Deck d;
    const std::string e = d.error("read_data " + dir.path.string());
    EXPECT_NE(e.find("it is a directory"), std::string::npos) << e;
}

} // namespace
} // namespace granula
