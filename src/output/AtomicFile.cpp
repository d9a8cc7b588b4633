#include "output/AtomicFile.h"

#include "core/Error.h"

#include <cstdio>
#include <system_error>

#include <unistd.h>

namespace granula {

std::string make_parent_directories(const std::filesystem::path& file) {
    const auto dir = file.parent_path();
    if (dir.empty()) return "";
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    return ec ? "cannot create directory '" + dir.string() + "': " + ec.message() : "";
}

AtomicFile::AtomicFile(std::filesystem::path target) : target_(std::move(target)) {
    const auto dir = target_.parent_path();
    if (const std::string error = make_parent_directories(target_); !error.empty())
        throw RunError("Cannot write '" + target_.string() + "': " + error);
    std::string name(1, '.'); // built in place: gcc 12 warns falsely on "." + string
    name += target_.filename().string();
    name += ".tmp";
    temp_ = dir / name;
}

AtomicFile::~AtomicFile() {
    if (!committed_) {
        std::error_code ec;
        std::filesystem::remove(temp_, ec); // best effort: the target is untouched either way
    }
}

void AtomicFile::commit() {
    std::error_code ec;
    std::filesystem::rename(temp_, target_, ec);
    if (ec)
        throw RunError("Cannot rename '" + temp_.string() + "' to '" + target_.string() +
                       "': " + ec.message());
    committed_ = true;
}

void write_file_atomically(const std::filesystem::path& target, std::string_view content,
                           Durability durability) {
    AtomicFile file(target);
    std::FILE* f = std::fopen(file.temp_path().c_str(), "wb");
    if (!f) throw RunError("Cannot open '" + file.temp_path().string() + "' for writing");
    const bool ok = std::fwrite(content.data(), 1, content.size(), f) == content.size();
    // fsync before the rename: after a power cut the new name never points at missing data.
    const bool synced = durability == Durability::process_crash ||
                        (std::fflush(f) == 0 && ::fsync(::fileno(f)) == 0);
    const bool closed = std::fclose(f) == 0;
    if (!ok || !synced || !closed)
        throw RunError("Cannot write '" + file.temp_path().string() + "'");
    file.commit();
}

} // namespace granula
