#pragma once
// dump vtk: snapshots that ParaView opens as they are (VTK XML, written with VTK's own writers).
//
// Syntax:  dump ID group vtk N file.*.vtm [keyword value ...]
//          dump_modify ID keyword value ...   (keywords below, also accepted after the file name)
//
// Each dump step writes one multiblock file (`*` replaced by the step, zero-padded to `pad`
// digits) whose blocks are VTK XML PolyData files in a directory of the same name:
//   file.000100.vtm                 blocks, by name: grains, contacts, walls, strain
//   file.000100/grains.vtp          one polygon cell per grain: its true outline
//   file.000100/contacts.vtp        one line cell per contact point, between the grain centres
//   file.000100/walls.vtp           one line cell per wall
//   file.000100/strain.vtp          Delaunay triangles of an s2 compute, with I_d per triangle
// and a collection file.pvd (the file name without `*` and the separator before it) listing
// every snapshot with its simulated time, so ParaView plays the series in real time. Every file,
// the collection included, is written under a temporary name and renamed when complete: a run
// killed at any moment leaves only complete files and a valid series.
//
// Outlines: polygons exactly; discs and clumps as the boundary of the union of their member
// discs (arcs of each disc not covered by the others), cut into chords of at most 2 pi/segments
// with vertices on the circles. A disc of radius r drawn with n chords has the area
// (n/2) r^2 sin(2 pi/n): relative error 1 - sin(x)/x ~ x^2/6 with x = 2 pi/n (0.64% at n = 32).
//
// Keywords (dump_modify):
//   segments N          chords per full circle for discs and clumps (default 32, at least 3)
//   precision P         float32 (default) or float64 for points and real-valued data
//   compression C       zlib (= on, default), lz4, off (= none)
//   level L             compression level 1-9 (default 1: fastest)
//   pad N               digits of the step number in file names (default 0: no padding)
//   fields F ...        blocks to write, among grains contacts walls strain
//                       (default: grains contacts walls, plus strain when s2 is set)
//   rattlers c_ID|none  add the rattler flag of a coordination compute to the grains
//   s2 c_ID|none        add the strain block from an s2 compute
//   point_velocity yes|no   rigid-body velocity at each outline vertex (default no)
//   every N             as the dump command's N
// Units: those of the simulation (SI per unit thickness): forces N/m, stresses N/m.
#include "api/Style.h"
#include "core/Vec2.h"
#include "output/PvdCollection.h"

#include <vtkSmartPointer.h>

#include <array>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

class vtkPolyData;

namespace granula {

class VtkDump : public Dump {
public:
    enum Block { grains_block = 0, contacts_block, walls_block, strain_block, block_count };
    static constexpr std::array<const char*, block_count> block_names = {"grains", "contacts",
                                                                         "walls", "strain"};

    VtkDump(Simulation& sim, const std::string& id, const std::string& group, const Args& args);
    ~VtkDump() override;

    void init() override;
    bool needs_contacts() const override { return fields_[contacts_block]; }
    void write() override;
    void modify(const Args& args) override;

    /// The snapshot file of a step and the collection (for tests and tools).
    std::filesystem::path file_for_step(long long step) const;
    const PvdCollection& collection() const { return pvd_; }
    bool writes(Block b) const { return fields_[b]; }

    // The blocks as VTK data, built from the current state (public for tests).
    vtkSmartPointer<vtkPolyData> build(Block b);

private:
    template <class Real> void fill_grains(vtkPolyData& out);
    template <class Real> void fill_contacts(vtkPolyData& out);
    template <class Real> void fill_walls(vtkPolyData& out);
    template <class Real> void fill_strain(vtkPolyData& out);
    void add_time(vtkPolyData& out) const;
    void write_piece(vtkPolyData& data, const std::filesystem::path& path);
    const std::vector<std::vector<Vec2>>& outline(int shape);
    bool contacts_current() const;

    std::string pattern_; ///< file name with `*`
    PvdCollection pvd_;
    int segments_ = 32;
    int pad_ = 0;
    bool float64_ = false;
    int compressor_ = 1; ///< 0 none, 1 zlib, 2 lz4
    int level_ = 1;
    bool point_velocity_ = false;
    std::array<bool, block_count> fields_{true, true, true, false};
    bool fields_set_ = false;
    std::string rattler_id_, s2_id_;

    std::vector<double> reference_theta_; ///< by tag; NaN until the grain is first seen
    std::vector<std::vector<std::vector<Vec2>>> outlines_; ///< by shape row
    std::vector<bool> outline_ready_;
    std::vector<std::uint32_t> scratch_;
    struct VtkState;
    std::unique_ptr<VtkState> vtk_;
};

} // namespace granula
