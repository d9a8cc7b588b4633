#pragma once
// Restart files: the whole state of a Simulation in one binary, zlib-compressed, checksummed
// file, from which a fresh process continues BIT-IDENTICALLY (doc/commands/write_restart.md).
//
// File layout (little-endian):
//   magic "\x89GRNRST\n" | u32 version | u32 flags | u64 payload bytes | u64 compressed bytes |
//   u32 crc32(compressed) | u32 crc32(payload) | u32 crc32(the 40 header bytes before it) |
//   compressed payload
// The payload holds, in order: clock and random generator, shapes, grains (forces included),
// walls, groups, regions, neighbour settings and list, the pair style (name, arguments, every
// pair_coeff line, its write_state), the fixes in deck order (id, group, style, arguments,
// write_state), then what only output reads: the computes and the contact table.
#include <cstdint>
#include <string>
#include <vector>

namespace granula {

class Simulation;

namespace restart {

constexpr std::uint32_t format_version = 2; // 2: walls keep their damping sum (servo gain)

/// The file's bytes for the current state.
std::vector<char> encode(const Simulation& sim);
/// Writes encode(sim) to `path` atomically (temporary file, fsync, rename).
void write_file(const Simulation& sim, const std::string& path);

/// Loads a restart file's bytes into `sim`, which must hold no scene yet (no box, no grains, no
/// styles). Every check (magic, version, length, checksums, the styles' own states) is made on a
/// scratch Simulation first, so on any error `sim` is left as it was; InputError says whether the
/// file is not a restart file, of another format version, truncated or corrupted. `name` is the
/// file's name for the messages.
void decode(Simulation& sim, const std::vector<char>& bytes, const std::string& name);
void read_file(Simulation& sim, const std::string& path);

/// A checksum of everything that drives the dynamics (the payload without computes and contact
/// table): read_restart keeps it, and the next run's setup reuses the saved forces only when the
/// deck changed none of it, so that continuing is bit-identical.
std::uint32_t dynamics_fingerprint(const Simulation& sim);

/// `*` in a file name replaced by the step (LAMMPS).
std::string expand_step(const std::string& name, long long step);

/// The periodic checkpoint of `restart N file [file2]`, when due at this step; returns the file
/// written or an empty string.
std::string write_periodic(Simulation& sim);
/// The file a failure or a signal writes: the periodic restart's next file when `restart` is set,
/// else granula.STEP.<what>.restart in the working directory.
std::string write_emergency(Simulation& sim, const std::string& what);

} // namespace restart
} // namespace granula
