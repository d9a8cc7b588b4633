#pragma once
// dump vtk: snapshots that ParaView opens as they are (VTK XML PolyData written with VTK's own
// writer, zlib-compressed appended binary).
//
// Syntax:  dump ID group vtk N file.*.vtp [keyword value ...]
//          dump_modify ID keyword value ...   (keywords below, also accepted after the file name)
//
// One file per block and per dump step (`*` = the step, zero-padded to `pad` digits), and one
// collection (.pvd) per block listing every snapshot with its simulated time:
//   file_grains.000100.vtp     one polygon cell per grain: its true outline
//   file_contacts.000100.vtp   one line cell per contact point, between the grain centres
//   file_walls.000100.vtp      one line cell per wall
//   file_strain.000100.vtp     the Delaunay triangles of an s2 compute, I_d per triangle
//   file_grains.pvd, file_contacts.pvd, file_walls.pvd, file_strain.pvd
// (`file` is the pattern before `*`, without the separator in front of `*`). Separate series and
// not a multiblock: in ParaView each block is then its own pipeline source, coloured on its own
// and filtered directly (Tube on contacts, no Extract Block), and a user can load just the
// grains of a long run. Every file, each collection included, is written under a temporary name
// and renamed when complete: a run killed at any moment leaves only complete files and valid
// series.
//
// Outlines: polygons exactly; discs and clumps as the boundary of the union of their member
// discs (arcs not covered by the other members), cut into chords of at most 2 pi/segments with
// vertices on the circles, so the outline is inscribed in the grain and loses exactly the
// circular segments r^2 (d - sin d)/2 of its chords of angle d: a disc drawn with n chords has
// the area (n/2) r^2 sin(2 pi/n), relative error 1 - sin(x)/x ~ x^2/6 with x = 2 pi/n (0.64% at
// n = 32). A shape whose outline has several loops (a hole, separate members) is still one cell:
// the loops are joined by zero-width bridges, so the shoelace area of the cell stays exact.
//
// Keywords (dump_modify):
//   segments N          chords per full circle for discs and clumps (default 32, at least 3)
//   precision P         float32 (default) or float64 for points and real-valued data
//   compression C       on (= zlib, default: zlib format written by libdeflate, or by zlib in a
//                       build without it), zlib-classic (the same format written by zlib), lz4,
//                       off (= none)
//   level L             compression level 1-9 (default 1: fastest)
//   pad N               digits of the step number in file names (default 0: no padding)
//   fields B ...        blocks to write, among grains contacts walls strain (default: grains
//                       contacts walls, and strain once an s2 compute is named)
//   s2 c_ID|none        the s2 compute whose triangles and I_d make the strain block
//   rattlers c_ID|none  rattler flag of a coordination compute on the grains (default: the
//                       first coordination compute of the deck, when there is one)
//   point_velocity yes|no   rigid-body velocity at each outline vertex (default no)
//   reference now       rotation is measured from the orientations of the next snapshot
//                       (default: from the first snapshot)
//   every N             as the dump command's N
//   async yes|no        write in a background thread (default yes) or on the main thread
//
// Writing (async yes): the main thread fills the snapshot's arrays, in buffers kept from one
// snapshot to the next, and hands them to one writer thread (started per snapshot, joined before
// the next), which runs VTK's writer, compresses, renames each file whole and then updates its
// collection, while the run goes on. At most one
// snapshot is in flight: the next dump, dump_modify, the end of a run, a stop on a signal and the
// destruction of the dump (undump, clear, exit, an error) wait for it. A writer's error is thrown
// as a RunError on the main thread by the next of these (the destructor, which cannot throw,
// prints it as a warning).
// Units: those of the simulation (SI per unit thickness): forces N/m, stresses N/m.
#include "api/Style.h"
#include "core/Vec2.h"
#include "output/PvdCollection.h"

#include <vtkSmartPointer.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

class vtkPolyData;
class vtkIdTypeArray;
class vtkCellArray;
template <class T> class vtkAOSDataArrayTemplate;

namespace granula {

class CoordinationCompute;
class DeflateCompressor;
class S2Compute;

class VtkDump : public Dump {
public:
    enum Block { grains_block = 0, contacts_block, walls_block, strain_block, block_count };
    static constexpr std::array<const char*, block_count> block_names = {"grains", "contacts",
                                                                         "walls", "strain"};

    VtkDump(Simulation& sim, const std::string& id, const std::string& group, const Args& args);
    ~VtkDump() override;

    void init() override;
    bool needs_contacts() const override { return fields_[contacts_block]; }
    /// Builds the snapshot of the current step and writes it (in the background with async yes),
    /// after waiting for the previous one.
    void write() override;
    /// Waits for the snapshot in flight (RunError when it could not be written), then prints
    /// what the snapshots since the last call cost: one line, at the end of each run.
    void finish() override;
    void modify(const Args& args) override;

    /// The snapshot file of a block at a step, and the block's collection (tests and tools; the
    /// collection is current after finish()).
    std::filesystem::path file_for_step(Block b, long long step) const;
    const PvdCollection& collection(Block b) const { return pvd_[b]; }
    bool writes(Block b) const { return fields_[b]; }

private:
    struct Piece {
        Block block;
        std::filesystem::path path;
        vtkSmartPointer<vtkPolyData> data;
    };
    struct Snapshot {
        long long step = 0;
        double time = 0.0;
        std::vector<Piece> pieces;
    };

    /// A block as VTK data, built from the current state in the pool's buffers.
    vtkSmartPointer<vtkPolyData> build(Block b);
    /// Writes each piece (temporary file, rename), then adds it to its collection.
    void write_snapshot(const Snapshot& snapshot);
    /// Joins the writer thread; throws its error as a RunError (once).
    void wait_for_writer();
    /// A VTK array viewing the pool's next buffer (no copy, no fresh pages once warm).
    template <class ArrayT>
    vtkSmartPointer<ArrayT> pooled(const char* name, int components, std::size_t tuples);
    template <class T>
    vtkSmartPointer<vtkAOSDataArrayTemplate<T>> pooled_array(const char* name, int components,
                                                             vtkIdType tuples);
    vtkSmartPointer<vtkIdTypeArray> pooled_ids(std::size_t values);
    /// n separate lines, line c from point 2c to point 2c + 1 (contacts, walls), from the pool.
    vtkSmartPointer<vtkCellArray> separate_lines(std::size_t n);
    template <class Real> vtkSmartPointer<vtkPolyData> grains_data();
    template <class Real> vtkSmartPointer<vtkPolyData> contacts_data();
    template <class Real> vtkSmartPointer<vtkPolyData> walls_data();
    template <class Real> vtkSmartPointer<vtkPolyData> strain_data();
    void add_time(vtkPolyData& out) const;
    void write_piece(vtkPolyData& data, const std::filesystem::path& path);
    /// Outline of a shape row at unit scale in the body frame, loops already bridged into one.
    const std::vector<Vec2>& outline(int shape);
    bool contacts_current() const;
    void parse_keywords(const Args& args, std::size_t first);

    std::string prefix_, suffix_; ///< the file pattern around `*`, separator kept in prefix_
    std::string base_;            ///< prefix_ without its trailing separator
    std::vector<PvdCollection> pvd_;
    std::uint32_t groupbit_ = 1;
    int segments_ = 32;
    int pad_ = 0;
    bool float64_ = false;
    /// 0 none, 1 zlib (libdeflate; zlib when built without it), 2 lz4, 3 zlib-classic (zlib)
    int compressor_ = 1;
    int level_ = 1;
#ifdef GRANULA_HAVE_LIBDEFLATE
    /// zlib's compressor: made on first use, then used only by the thread writing a snapshot.
    vtkSmartPointer<DeflateCompressor> deflate_;
#endif
    bool sync_ = false; ///< dump_modify sync: fsync every file before its rename
    bool point_velocity_ = false;
    bool reset_reference_ = false;
    std::array<bool, block_count> fields_{true, true, true, false};
    bool fields_set_ = false; ///< `fields` given: naming s2 does not add the strain block
    std::string s2_id_;       ///< empty: no strain block
    S2Compute* s2_ = nullptr;
    std::string rattler_id_;    ///< empty: the first coordination compute, if any
    bool rattlers_off_ = false; ///< rattlers none
    CoordinationCompute* rattlers_ = nullptr;

    std::vector<double> reference_theta_;     ///< by tag; NaN until the grain is first seen
    std::vector<std::vector<Vec2>> outlines_; ///< by shape row
    std::vector<int> outline_segments_;       ///< segments each outline was made with (0: none)

    bool async_ = true; ///< dump_modify async
    /// Memory of the arrays of a snapshot, reused in the same order by the next one: fresh
    /// allocations would cost a page fault per 4 kB, most of the building time on a VM.
    std::vector<std::vector<std::byte>> pool_;
    std::size_t pool_used_ = 0;
    Snapshot in_flight_;       ///< read by the writer thread until finish() joins it
    std::thread writer_;       ///< the snapshot being written (not joinable: none)
    std::string writer_error_; ///< set by the writer thread, thrown by finish()
    /// Seconds (wall unless CPU) and bytes of the snapshots since the last report. The writer
    /// adds to writing*, bytes; the main thread to the others, never while the writer runs.
    struct Cost {
        int snapshots = 0;
        double building = 0, waiting = 0, writing_here = 0, writing = 0, writing_cpu = 0;
        double bytes = 0;
    } cost_;
};

} // namespace granula
