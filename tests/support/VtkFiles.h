#pragma once
// What the dump vtk tests share: a dump vtk added to a Scene, a file's bytes, and a .vtp file
// read back with VTK's own XML reader (a reader error fails the calling test).
#include "styles/dump/vtk.h"
#include "support/Scene.h"

#include <gtest/gtest.h>

#include <vtkPolyData.h>
#include <vtkSmartPointer.h>
#include <vtkXMLPolyDataReader.h>

#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>

namespace granula::test {

/// `dump ID group vtk ARGS` on the scene; the dump stays owned by the simulation.
inline VtkDump& add_vtk_dump(Scene& s, const std::string& id, const std::string& args,
                             const std::string& group = "all") {
    auto dump = DumpRegistry::instance().get("vtk", "dump style")(s.sim, id, group, words(args));
    auto& ref = dynamic_cast<VtkDump&>(*dump);
    s.sim.add_dump(std::move(dump));
    return ref;
}

inline std::string bytes_of(const std::filesystem::path& file) {
    std::ifstream in(file, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

inline vtkSmartPointer<vtkPolyData> read_vtp(const std::filesystem::path& file) {
    auto reader = vtkSmartPointer<vtkXMLPolyDataReader>::New();
    reader->SetFileName(file.c_str());
    reader->Update();
    EXPECT_EQ(reader->GetErrorCode(), 0u) << file;
    return reader->GetOutput();
}

} // namespace granula::test
