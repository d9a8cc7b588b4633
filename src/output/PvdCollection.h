#pragma once
// A ParaView collection (.pvd): the list of a dump's snapshots with their simulated times, so that
// ParaView plays the series with real time values. The whole file is rewritten atomically after
// every snapshot (AtomicFile): a run killed at any moment leaves a valid collection listing every
// snapshot that was completely written.
#include "output/AtomicFile.h"

#include <filesystem>
#include <string>
#include <vector>

namespace granula {

class PvdCollection {
public:
    struct Entry {
        long long step = 0;
        double time = 0.0;
        std::string file; ///< relative to the collection's directory
    };

    explicit PvdCollection(std::filesystem::path path) : path_(std::move(path)) {}

    /// fsync each rewrite (power_loss) or rely on the atomic rename alone (process_crash).
    Durability durability = Durability::power_loss;

    /// Adds a snapshot (replacing one of the same step) and rewrites the collection.
    /// `file` is the snapshot's path; it is stored relative to the collection's directory.
    void add(long long step, double time, const std::filesystem::path& file);
    /// The XML text of the collection as it stands.
    std::string text() const;
    const std::filesystem::path& path() const { return path_; }
    const std::vector<Entry>& entries() const { return entries_; }

private:
    std::filesystem::path path_;
    std::vector<Entry> entries_;
};

} // namespace granula
