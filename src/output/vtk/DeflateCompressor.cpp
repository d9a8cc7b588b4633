#include "src/output/vtk/DeflateCompressor.h"

#include <algorithm>
#include <libdeflate.h>

namespace granula {

DeflateCompressor* DeflateCompressor::New() {
    auto* c = new DeflateCompressor;
    c->InitializeObjectBase();
    return c;
}

DeflateCompressor::DeflateCompressor() {
    CompressionLevel = 1;
}

DeflateCompressor::~DeflateCompressor() {
    libdeflate_free_compressor(compressor_);
    libdeflate_free_decompressor(decompressor_);
}

int DeflateCompressor::libdeflate_level(int level) {
    // 8 and 9 ("best") take libdeflate's near-optimal parser (10-12): on a snapshot of 5,000
    // clumps it is both smaller and faster than its lazy levels 8-9 (doc/styles/dump/vtk.md).
    level = std::clamp(level, 1, 9);
    return level <= 7 ? level : level == 8 ? 10 : 12;
}

void DeflateCompressor::SetCompressionLevel(int level) {
    level = std::clamp(level, 1, 9);
    if (level == CompressionLevel) return;
    CompressionLevel = level;
    Modified();
}

libdeflate_compressor* DeflateCompressor::compressor() {
    if (compressor_ && compressor_level_ == CompressionLevel) return compressor_;
    libdeflate_free_compressor(compressor_);
    compressor_ = libdeflate_alloc_compressor(libdeflate_level(CompressionLevel));
    compressor_level_ = compressor_ ? CompressionLevel : 0;
    return compressor_;
}

size_t DeflateCompressor::GetMaximumCompressionSpace(size_t size) {
    // NULL: a bound valid for every level, so that it holds whatever the level is at compression.
    return libdeflate_zlib_compress_bound(nullptr, size);
}

size_t DeflateCompressor::CompressBuffer(unsigned char const* uncompressed,
                                         size_t uncompressed_size, unsigned char* compressed,
                                         size_t compression_space) {
    libdeflate_compressor* c = compressor();
    if (!c) {
        vtkErrorMacro("libdeflate: cannot allocate a compressor of level "
                      << libdeflate_level(CompressionLevel));
        return 0;
    }
    // 0 when the output does not fit, which a space of GetMaximumCompressionSpace rules out.
    const size_t n =
        libdeflate_zlib_compress(c, uncompressed, uncompressed_size, compressed, compression_space);
    if (n == 0) vtkErrorMacro("libdeflate: compressed data does not fit in " << compression_space);
    return n;
}

size_t DeflateCompressor::UncompressBuffer(unsigned char const* compressed, size_t compressed_size,
                                           unsigned char* uncompressed, size_t uncompressed_size) {
    if (!decompressor_) decompressor_ = libdeflate_alloc_decompressor();
    if (!decompressor_) {
        vtkErrorMacro("libdeflate: cannot allocate a decompressor");
        return 0;
    }
    size_t n = 0;
    const libdeflate_result r = libdeflate_zlib_decompress(
        decompressor_, compressed, compressed_size, uncompressed, uncompressed_size, &n);
    if (r != LIBDEFLATE_SUCCESS) {
        vtkErrorMacro("libdeflate: zlib data does not decompress (error " << static_cast<int>(r)
                                                                          << ")");
        return 0;
    }
    return n;
}

} // namespace granula
