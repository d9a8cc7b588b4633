#pragma once
// The compressor behind dump vtk's `compression zlib` (the default): zlib-format blocks (RFC 1950,
// the format vtkZLibDataCompressor reads and writes) compressed by libdeflate, about twice as fast
// as zlib on a snapshot's arrays at the same format and a slightly smaller size.
//
// Not a style (it registers nothing): a helper of styles/dump/vtk.cpp, under styles/ because it
// needs VTK, which only the styles link.
//
// It derives from vtkZLibDataCompressor and declares no VTK type macro, so GetClassName() stays
// "vtkZLibDataCompressor": the writer puts that name in each file's `compressor="..."`, and
// ParaView and every stock VTK reader then open the files with their own zlib decompressor.
//
// Levels: the writer's scale 1-9 (vtkDataCompressor's) maps to libdeflate's 1-12 by
// libdeflate_level(): 1-7 as they are (libdeflate's levels follow zlib's scale), 8 to 10 and
// 9 ("best") to 12, libdeflate's near-optimal levels, which on snapshot data are both smaller and
// faster than its lazy levels 8-9.
//
// Not thread-safe: a libdeflate compressor holds its match-finder state, so one object serves one
// thread at a time (dump vtk keeps one per dump, used only by the thread writing its snapshot).
#include <vtkZLibDataCompressor.h>

#include <cstddef>

struct libdeflate_compressor;
struct libdeflate_decompressor;

namespace granula {

class DeflateCompressor : public vtkZLibDataCompressor {
public:
    // No vtkTypeMacro: the class name VTK writes into files must stay vtkZLibDataCompressor.
    using Superclass = vtkZLibDataCompressor;
    static DeflateCompressor* New();

    /// libdeflate's level (1-12) for a VTK compression level (1-9, clamped).
    static int libdeflate_level(int level);

    size_t GetMaximumCompressionSpace(size_t size) override;
    /// 1-9 (clamped, as VTK's writer clamps); 0, zlib's "store", is taken as 1.
    void SetCompressionLevel(int level) override;
    int GetCompressionLevel() override { return CompressionLevel; }

protected:
    DeflateCompressor();
    ~DeflateCompressor() override;

    size_t CompressBuffer(unsigned char const* uncompressed, size_t uncompressed_size,
                          unsigned char* compressed, size_t compression_space) override;
    size_t UncompressBuffer(unsigned char const* compressed, size_t compressed_size,
                            unsigned char* uncompressed, size_t uncompressed_size) override;

private:
    /// The libdeflate compressor of the current level (allocated on first use).
    libdeflate_compressor* compressor();

    libdeflate_compressor* compressor_ = nullptr;
    int compressor_level_ = 0; ///< the VTK level compressor_ was allocated for
    libdeflate_decompressor* decompressor_ = nullptr;
};

} // namespace granula
