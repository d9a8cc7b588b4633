// A restart file whose counts were edited and whose checksums were then recomputed passes every
// checksum: read_restart must still refuse it, naming the count that is too large, before it
// allocates anything (it used to fail at `run` with "cannot create std::vector larger than
// max_size()").
#include "support/Deck.h"
#include "support/TempDir.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>
#include <zlib.h>

namespace granula {
namespace {

using test::Deck;
using test::TempDir;

std::vector<char> read_bytes(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::uint32_t crc(const char* p, std::size_t n) {
    return static_cast<std::uint32_t>(
        crc32(crc32(0L, Z_NULL, 0), reinterpret_cast<const Bytef*>(p), static_cast<uInt>(n)));
}

template <class T> void put_at(char* p, T v) {
    std::memcpy(p, &v, sizeof v);
}

/// The restart format (src/restart/Restart.cpp): a 44-byte header (magic, version, flags,
/// payload size u64 at 16, packed size u64 at 24, crc32 of the packed data at 32, of the payload
/// at 36, of the header's first 40 bytes at 40), then the zlib-packed payload. Replaces the u64
/// just before the string `name` (written as a u64 length and its characters) by `count`, and
/// recomputes every size and checksum the way the reader checks them.
std::vector<char> with_count_before(const std::vector<char>& file, const std::string& name,
                                    std::uint64_t count) {
    std::uint64_t payload_size = 0;
    std::memcpy(&payload_size, file.data() + 16, 8);
    std::vector<char> payload(payload_size);
    uLongf out = static_cast<uLongf>(payload_size);
    EXPECT_EQ(uncompress(reinterpret_cast<Bytef*>(payload.data()), &out,
                         reinterpret_cast<const Bytef*>(file.data() + 44),
                         static_cast<uLong>(file.size() - 44)),
              Z_OK);
    std::string pattern(8, '\0');
    put_at<std::uint64_t>(pattern.data(), name.size());
    pattern += name;
    const std::string text(payload.begin(), payload.end());
    const std::size_t at = text.find(pattern);
    EXPECT_NE(at, std::string::npos) << name;
    EXPECT_EQ(text.find(pattern, at + 1), std::string::npos) << name << " is not unique";
    EXPECT_GE(at, 8u);
    put_at<std::uint64_t>(payload.data() + at - 8, count);

    uLongf packed_size = compressBound(static_cast<uLong>(payload.size()));
    std::vector<char> packed(packed_size);
    EXPECT_EQ(compress2(reinterpret_cast<Bytef*>(packed.data()), &packed_size,
                        reinterpret_cast<const Bytef*>(payload.data()),
                        static_cast<uLong>(payload.size()), 1),
              Z_OK);
    packed.resize(packed_size);
    std::vector<char> edited(file.begin(), file.begin() + 44);
    put_at<std::uint64_t>(edited.data() + 24, packed.size());
    put_at<std::uint32_t>(edited.data() + 32, crc(packed.data(), packed.size()));
    put_at<std::uint32_t>(edited.data() + 36, crc(payload.data(), payload.size()));
    put_at<std::uint32_t>(edited.data() + 40, crc(edited.data(), 40));
    edited.insert(edited.end(), packed.begin(), packed.end());
    return edited;
}

TEST(RestartCounts, EditedCountsAreRefusedAtReadRestart) {
    TempDir dir;
    const std::string original = dir / "original.restart";
    {
        Deck d;
        d.run("units si\n"
              "region simbox block 0 0.02 0 0.02\n"
              "create_box simbox\n"
              "create_grains 10 shape clump alpha 0.3 radius 0.001 area_ratio 2 density 2600 "
              "seed 7\n"
              "pair_style clump\n"
              "pair_coeff * * kn 1e5 mu 0.5 damping 0.1\n"
              "timestep 2e-5\n"
              "fix integrate_all all verlet\n"
              "thermo 0\n"
              "run 10\n"
              "write_restart " +
              original);
    }
    const std::vector<char> file = read_bytes(original);
    ASSERT_GT(file.size(), 44u);
    {
        // the unedited file, rewritten by the same code, reads back: the editing is sound
        const std::string same = dir / "same.restart";
        const std::vector<char> bytes = with_count_before(file, "integrate_all", 1);
        std::ofstream(same, std::ios::binary).write(bytes.data(), std::ssize(bytes));
        Deck d;
        EXPECT_EQ(d.error("read_restart " + same + "\nrun 2"), "no error");
    }
    struct Case {
        const char* name;  ///< the string just after the count
        const char* count; ///< what the error calls it
    };
    for (const Case c : {Case{"integrate_all", "fixes"}, Case{"simbox", "regions"}}) {
        for (const std::uint64_t huge : {std::uint64_t{1} << 40, ~std::uint64_t{0}}) {
            const std::string edited = dir / (std::string(c.count) + ".restart");
            const std::vector<char> bytes = with_count_before(file, c.name, huge);
            std::ofstream(edited, std::ios::binary).write(bytes.data(), std::ssize(bytes));
            Deck d;
            const std::string error = d.error("read_restart " + edited);
            EXPECT_NE(error.find("Restart file '" + edited + "' is inconsistent: the count of " +
                                 c.count + " is " + std::to_string(huge) + ", too large: the "),
                      std::string::npos)
                << error;
            EXPECT_NE(error.find("bytes of state left hold at most"), std::string::npos) << error;
        }
    }
}

} // namespace
} // namespace granula
