#include "output/AtomicFile.h"

#include "core/Error.h"

#include <cerrno>
#include <cstring>
#include <system_error>

#include <fcntl.h>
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

std::string AtomicFile::failure(const std::string& what, int error) const {
    return "Cannot write '" + target_.string() + "': " + what + " '" + temp_.string() +
           "': " + (error != 0 ? std::strerror(error) : "input/output error") + " (any previous '" +
           target_.filename().string() + "' is left as it was)";
}

void write_file_atomically(const std::filesystem::path& target, std::string_view content,
                           Durability durability) {
    AtomicFile file(target);
    // POSIX calls rather than stdio: each failure is seen where it happens, with its errno.
    const int fd = ::open(file.temp_path().c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
    if (fd < 0) throw RunError(file.failure("cannot create", errno));
    auto fail = [&](const char* what) {
        const int error = errno;
        ::close(fd);
        throw RunError(file.failure(what, error));
    };
    const char* data = content.data();
    std::size_t left = content.size();
    while (left > 0) {
        const ssize_t n = ::write(fd, data, left);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) {
            if (n == 0) errno = ENOSPC; // write(2) makes no progress only when out of room
            fail("cannot write");
        }
        data += n;
        left -= static_cast<std::size_t>(n);
    }
    // fsync before the rename: after a power cut the new name never points at missing data.
    if (durability == Durability::power_loss && ::fsync(fd) != 0) fail("cannot sync");
    if (::close(fd) != 0) throw RunError(file.failure("cannot close", errno));
    file.commit();
}

} // namespace granula
