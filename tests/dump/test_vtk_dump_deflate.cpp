// dump vtk's `compression zlib` (libdeflate writing zlib-format blocks): the files name
// vtkZLibDataCompressor, VTK's stock reader gives back every array bit for bit as a `compression
// off` snapshot of the same state, and every compressed block is plain zlib (zlib's own
// uncompress() restores the uncompressed file's bytes). The compressor itself: its class name,
// its level mapping, and round trips through stock zlib in both directions. Built without
// libdeflate, `compression zlib` is zlib's: the files are checked the same way, and the tests of
// libdeflate's own bytes and of its compressor class are skipped.
#ifdef GRANULA_HAVE_LIBDEFLATE
#include "src/output/vtk/DeflateCompressor.h"
#endif
#include "styles/dump/vtk.h"
#include "support/Scene.h"
#include "support/TempDir.h"
#include "support/VtkFiles.h"

#include <gtest/gtest.h>

#include <vtkAbstractArray.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkFieldData.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>
#include <vtkUnsignedCharArray.h>
#include <vtkXMLPolyDataReader.h>
#include <vtkZLibDataCompressor.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>
#include <zlib.h>

namespace granula::test {
namespace {

namespace fs = std::filesystem;

/// 400 discs and trimers on a grid, pressed into their neighbours, moving and turning: grain
/// files of several 32 kB blocks (VTK's block size), hundreds of contacts, real-valued data that
/// does not compress to nothing.
struct PackedScene {
    Scene s;
    PackedScene() {
        s.box(0, 21, 0, 21);
        s.pair("kn 1e6 mu 0.5 damping 0.1");
        const int trimer = s.sim.shapes.add_trimer("trimer", 0.3);
        for (int i = 0; i < 20; ++i)
            for (int j = 0; j < 20; ++j) {
                const Vec2 x{1.0 + 0.97 * i, 1.0 + 0.97 * j};
                const Vec2 v{std::sin(1.3 * i + 0.7 * j), std::cos(0.4 * i - 1.1 * j)};
                if ((i + j) % 3 == 0)
                    s.grain(trimer, x, 0.45, 0.1 * i + 0.37 * j, 1.0, v, 0.01 * (i - j));
                else
                    s.disc(x, 0.5, 1.0, v, 0.02 * (j - i));
            }
        s.integrator("verlet");
        s.dt(1e-5);
    }
};

/// Both arrays hold the same type, shape and bytes.
void expect_same_array(vtkAbstractArray* a, vtkAbstractArray* b, const std::string& what) {
    ASSERT_NE(a, nullptr) << what;
    ASSERT_NE(b, nullptr) << what;
    EXPECT_EQ(a->GetDataType(), b->GetDataType()) << what;
    EXPECT_EQ(a->GetNumberOfComponents(), b->GetNumberOfComponents()) << what;
    ASSERT_EQ(a->GetNumberOfValues(), b->GetNumberOfValues()) << what;
    const auto bytes = static_cast<std::size_t>(a->GetNumberOfValues()) *
                       static_cast<std::size_t>(a->GetDataTypeSize());
    if (bytes == 0) return; // an empty array may have no storage: memcmp(nullptr, ...) is UB
    EXPECT_EQ(std::memcmp(a->GetVoidPointer(0), b->GetVoidPointer(0), bytes), 0)
        << what << " differs";
}

void expect_same_arrays(vtkFieldData* a, vtkFieldData* b, const std::string& what) {
    ASSERT_EQ(a->GetNumberOfArrays(), b->GetNumberOfArrays()) << what;
    for (int k = 0; k < a->GetNumberOfArrays(); ++k) {
        vtkAbstractArray* x = a->GetAbstractArray(k);
        expect_same_array(x, b->GetAbstractArray(x->GetName()), what + " " + x->GetName());
    }
}

/// Points, cells and every point, cell and field array of two files, byte for byte.
void expect_same_data(const fs::path& file, const fs::path& reference) {
    auto a = read_vtp(file), b = read_vtp(reference);
    const std::string what = file.filename().string();
    ASSERT_GT(b->GetNumberOfCells(), 0) << what;
    expect_same_array(a->GetPoints()->GetData(), b->GetPoints()->GetData(), what + " points");
    for (auto cells : {&vtkPolyData::GetPolys, &vtkPolyData::GetLines}) {
        vtkCellArray* x = (a.Get()->*cells)();
        vtkCellArray* y = (b.Get()->*cells)();
        expect_same_array(x->GetOffsetsArray(), y->GetOffsetsArray(), what + " offsets");
        expect_same_array(x->GetConnectivityArray(), y->GetConnectivityArray(),
                          what + " connectivity");
    }
    expect_same_arrays(a->GetPointData(), b->GetPointData(), what + " point data");
    expect_same_arrays(a->GetCellData(), b->GetCellData(), what + " cell data");
    expect_same_arrays(a->GetFieldData(), b->GetFieldData(), what + " field data");
}

/// The XML header of a .vtp (everything before its appended data).
std::string header_of(const fs::path& file) {
    const std::string all = bytes_of(file);
    return all.substr(0, all.find("<AppendedData"));
}

/// The appended data of a .vtp written raw with UInt64 headers: from after the '_' marker to the
/// closing tag.
std::string appended_of(const fs::path& file) {
    const std::string all = bytes_of(file);
    const auto open = all.find("<AppendedData encoding=\"raw\">");
    EXPECT_NE(open, std::string::npos) << file;
    const auto start = all.find('_', open) + 1;
    const auto end = all.rfind("</AppendedData>");
    std::string data = all.substr(start, end - start);
    return data.substr(0, data.find_last_not_of(" \n") + 1);
}

std::uint64_t u64_at(const std::string& s, std::size_t at) {
    std::uint64_t v = 0;
    std::memcpy(&v, s.data() + at, sizeof v);
    return v;
}

TEST(VtkDumpDeflate, StockReaderGetsTheUncompressedSnapshotBitForBit) {
    TempDir dir;
    PackedScene scene;
    std::vector<VtkDump*> dumps;
    for (const char* mode : {"zlib", "zlib-classic", "off"})
        dumps.push_back(&add_vtk_dump(scene.s, std::string("d_") + mode,
                                      std::string("1 ") + dir.file(std::string(mode) + "/s.*.vtp") +
                                          " point_velocity yes compression " + mode));
    // float64 too: its mantissas compress differently from float32's.
    dumps.push_back(
        &add_vtk_dump(scene.s, "d64", "1 " + dir.file("zlib64/s.*.vtp") + " precision float64"));
    dumps.push_back(&add_vtk_dump(scene.s, "d64off",
                                  "1 " + dir.file("off64/s.*.vtp") + " precision float64 " +
                                      "compression off"));
    scene.s.setup();
    ASSERT_GT(scene.s.sim.contacts.points.size(), 200u);
    scene.s.step(3);
    for (VtkDump* d : dumps) {
        d->write();
        d->finish();
    }
    int compared = 0;
    for (const char* block : {"grains", "contacts", "walls"}) {
        const std::string name = std::string("s_") + block + ".3.vtp";
        const fs::path off = dir.path / "off" / name;
        EXPECT_EQ(header_of(off).find("compressor="), std::string::npos);
        for (const char* mode : {"zlib", "zlib-classic"}) {
            const fs::path file = dir.path / mode / name;
            EXPECT_NE(header_of(file).find("compressor=\"vtkZLibDataCompressor\""),
                      std::string::npos)
                << file;
            expect_same_data(file, off);
            ++compared;
        }
        expect_same_data(dir.path / "zlib64" / name, dir.path / "off64" / name);
    }
    EXPECT_EQ(compared, 6);
#ifdef GRANULA_HAVE_LIBDEFLATE
    // Two different compressors of one format: the same arrays, other bytes.
    EXPECT_NE(bytes_of(dir.path / "zlib" / "s_grains.3.vtp"),
              bytes_of(dir.path / "zlib-classic" / "s_grains.3.vtp"));
#else
    // Without libdeflate, `zlib` is zlib-classic: the same bytes.
    EXPECT_EQ(bytes_of(dir.path / "zlib" / "s_grains.3.vtp"),
              bytes_of(dir.path / "zlib-classic" / "s_grains.3.vtp"));
#endif
    // Compressed (level 1 here is ~1% larger than zlib's level 1 on this small scene: not
    // asserted either way).
    EXPECT_LT(fs::file_size(dir.path / "zlib" / "s_grains.3.vtp"),
              fs::file_size(dir.path / "off" / "s_grains.3.vtp") / 2);
}

TEST(VtkDumpDeflate, EveryBlockIsPlainZlibAndRestoresTheUncompressedBytes) {
    TempDir dir;
    PackedScene scene;
    VtkDump& zlib = add_vtk_dump(scene.s, "z", "1 " + dir.file("z/s.*.vtp"));
    VtkDump& off = add_vtk_dump(scene.s, "o", "1 " + dir.file("o/s.*.vtp") + " compression off");
    VtkDump& best = add_vtk_dump(scene.s, "b", "1 " + dir.file("b/s.*.vtp") + " level 9");
    scene.s.setup();
    for (VtkDump* d : {&zlib, &off, &best}) {
        d->write();
        d->finish();
    }
    for (auto block : {VtkDump::grains_block, VtkDump::contacts_block, VtkDump::walls_block}) {
        // Uncompressed appended data: per array, a UInt64 byte count and the bytes.
        const std::string plain = appended_of(off.file_for_step(block, 0));
        std::string arrays;
        for (std::size_t at = 0; at < plain.size();) {
            const std::uint64_t n = u64_at(plain, at);
            arrays += plain.substr(at + 8, n);
            at += 8 + n;
        }
        ASSERT_GT(arrays.size(), 0u);
        for (VtkDump* d : {&zlib, &best}) {
            // Compressed: per array, UInt64 [blocks, block size, last block size, compressed
            // size of each block], then the blocks.
            const std::string packed = appended_of(d->file_for_step(block, 0));
            std::string restored;
            int blocks_seen = 0;
            for (std::size_t at = 0; at < packed.size();) {
                const std::uint64_t nblocks = u64_at(packed, at);
                const std::uint64_t block_size = u64_at(packed, at + 8);
                const std::uint64_t last_size = u64_at(packed, at + 16);
                std::size_t data = at + 24 + 8 * nblocks;
                for (std::uint64_t k = 0; k < nblocks; ++k) {
                    const std::uint64_t csize = u64_at(packed, at + 24 + 8 * k);
                    uLongf size = k + 1 == nblocks && last_size ? last_size : block_size;
                    const uLongf expected = size;
                    std::string out(size, '\0');
                    ASSERT_EQ(uncompress(reinterpret_cast<Bytef*>(out.data()), &size,
                                         reinterpret_cast<const Bytef*>(packed.data() + data),
                                         static_cast<uLong>(csize)),
                              Z_OK)
                        << "block " << k;
                    EXPECT_EQ(size, expected);
                    restored += out;
                    data += csize;
                    ++blocks_seen;
                }
                at = data;
            }
            EXPECT_EQ(restored.size(), arrays.size());
            EXPECT_TRUE(restored == arrays) << "block " << block << " differs once uncompressed";
            if (block == VtkDump::grains_block) {
                EXPECT_GT(blocks_seen, 20);
            }
        }
    }
    // Level 9 (libdeflate 12, or zlib's 9) is smaller than level 1.
    EXPECT_LT(fs::file_size(best.file_for_step(VtkDump::grains_block, 0)),
              fs::file_size(zlib.file_for_step(VtkDump::grains_block, 0)));
}

TEST(VtkDumpDeflate, CompressorIsNamedZlibAndRoundTripsThroughStockZlib) {
#ifndef GRANULA_HAVE_LIBDEFLATE
    GTEST_SKIP() << "built without libdeflate (GRANULA_USE_LIBDEFLATE=OFF or not found): no "
                    "DeflateCompressor to test";
#else
    auto deflate = vtkSmartPointer<DeflateCompressor>::New();
    EXPECT_STREQ(deflate->GetClassName(), "vtkZLibDataCompressor");
    EXPECT_TRUE(deflate->IsA("vtkZLibDataCompressor"));
    EXPECT_EQ(DeflateCompressor::libdeflate_level(0), 1);
    EXPECT_EQ(DeflateCompressor::libdeflate_level(1), 1);
    EXPECT_EQ(DeflateCompressor::libdeflate_level(6), 6);
    EXPECT_EQ(DeflateCompressor::libdeflate_level(7), 7);
    EXPECT_EQ(DeflateCompressor::libdeflate_level(8), 10);
    EXPECT_EQ(DeflateCompressor::libdeflate_level(9), 12);
    EXPECT_EQ(DeflateCompressor::libdeflate_level(15), 12);
    deflate->SetCompressionLevel(0);
    EXPECT_EQ(deflate->GetCompressionLevel(), 1);

    std::string input;
    for (int k = 0; k < 100000; ++k) {
        const float f = static_cast<float>(std::sin(0.001 * k) * k);
        input.append(reinterpret_cast<const char*>(&f), sizeof f);
    }
    const auto* in = reinterpret_cast<const unsigned char*>(input.data());
    auto zlib = vtkSmartPointer<vtkZLibDataCompressor>::New();
    for (int level : {1, 5, 9}) {
        deflate->SetCompressionLevel(level);
        EXPECT_EQ(deflate->GetCompressionLevel(), level);
        vtkSmartPointer<vtkUnsignedCharArray> packed;
        packed.TakeReference(deflate->Compress(in, input.size()));
        ASSERT_NE(packed, nullptr);
        const auto csize = static_cast<std::size_t>(packed->GetNumberOfTuples());
        EXPECT_GT(csize, 0u);
        EXPECT_LT(csize, input.size());
        EXPECT_LE(csize, deflate->GetMaximumCompressionSpace(input.size()));
        // Stock zlib and VTK's own zlib compressor read it...
        std::string out(input.size(), '\0');
        uLongf size = input.size();
        ASSERT_EQ(uncompress(reinterpret_cast<Bytef*>(out.data()), &size, packed->GetPointer(0),
                             static_cast<uLong>(csize)),
                  Z_OK);
        EXPECT_TRUE(out == input);
        std::string via_vtk(input.size(), '\0');
        EXPECT_EQ(zlib->Uncompress(packed->GetPointer(0), csize,
                                   reinterpret_cast<unsigned char*>(via_vtk.data()), input.size()),
                  input.size());
        EXPECT_TRUE(via_vtk == input);
        // ...and it reads what stock zlib wrote.
        zlib->SetCompressionLevel(level);
        vtkSmartPointer<vtkUnsignedCharArray> by_zlib;
        by_zlib.TakeReference(zlib->Compress(in, input.size()));
        std::string back(input.size(), '\0');
        EXPECT_EQ(deflate->Uncompress(by_zlib->GetPointer(0),
                                      static_cast<std::size_t>(by_zlib->GetNumberOfTuples()),
                                      reinterpret_cast<unsigned char*>(back.data()), input.size()),
                  input.size());
        EXPECT_TRUE(back == input);
    }
    // Corrupt data is an error (0), not a crash.
    const unsigned char junk[] = {0x78, 0x01, 0xff, 0xff, 0xff, 0xff};
    std::string out(64, '\0');
    deflate->GlobalWarningDisplayOff();
    EXPECT_EQ(deflate->Uncompress(junk, sizeof junk, reinterpret_cast<unsigned char*>(out.data()),
                                  out.size()),
              0u);
    deflate->GlobalWarningDisplayOn();
#endif
}

} // namespace
} // namespace granula::test
