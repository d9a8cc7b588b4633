#pragma once
// Files that never exist half-written under their final name: the content goes to a temporary
// file in the same directory (".NAME.tmp", hidden from file dialogs), which is renamed over the
// target only once it is complete. rename(2) within one file system is atomic, so a reader (or a
// run killed mid-way) sees either the previous complete file or the new complete one.
#include <filesystem>
#include <string>
#include <string_view>

namespace granula {

/// Creates the directories above `file` that do not exist yet, so that every output file of a
/// deck (log, time series, dumps) can name a folder of its own. Returns "" or the system's reason.
std::string make_parent_directories(const std::filesystem::path& file);

class AtomicFile {
public:
    /// Creates the target's directory if needed. Nothing is written yet.
    explicit AtomicFile(std::filesystem::path target);
    /// Removes the temporary file when commit() was not reached (an error on the way).
    ~AtomicFile();
    AtomicFile(const AtomicFile&) = delete;
    AtomicFile& operator=(const AtomicFile&) = delete;

    /// Where to write the content (a writer opens this path itself).
    const std::filesystem::path& temp_path() const { return temp_; }
    const std::filesystem::path& target() const { return target_; }
    /// Renames the temporary file over the target; throws RunError naming both on failure.
    void commit();
    /// The message of a failed write: the target, `what` failed on the temporary file, the
    /// system's reason for `error` (an errno), and that the previous target is untouched.
    std::string failure(const std::string& what, int error) const;

private:
    std::filesystem::path target_, temp_;
    bool committed_ = false;
};

/// How far a write must survive: the rename alone already protects against the process dying at
/// any point (the kernel keeps the data); surviving a power cut needs an fsync first, which costs
/// milliseconds per file on a virtual disk.
enum class Durability { process_crash, power_loss };

/// Writes `content` to `target` atomically (temporary file, then rename).
void write_file_atomically(const std::filesystem::path& target, std::string_view content,
                           Durability durability = Durability::power_loss);

} // namespace granula
