// dump vtk, read back with VTK's own XML reader: outlines (area of every polygon cell against the
// grain's exact area, polygons exactly, discs and clumps against the closed form of the chords'
// circular segments), cell and point counts, field values against hand-worked contact forces,
// the .pvd collections after each of several dumps, and no temporary file left behind.
#include "output/Outline.h"
#include "styles/compute/s2.h"
#include "styles/dump/vtk.h"
#include "support/Scene.h"
#include "support/TempDir.h"
#include "support/VtkFiles.h"

#include <gtest/gtest.h>

#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkFieldData.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>
#include <vtkXMLDataElement.h>
#include <vtkXMLDataParser.h>
#include <vtkXMLPolyDataReader.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>

namespace granula::test {
namespace {

namespace fs = std::filesystem;
constexpr double pi = std::numbers::pi;

/// The points of polygon or line cell c.
std::vector<Vec2> cell_points(vtkPolyData& data, vtkCellArray& cells, vtkIdType c) {
    vtkIdType n = 0;
    const vtkIdType* ids = nullptr;
    cells.GetCellAtId(c, n, ids);
    std::vector<Vec2> out;
    for (vtkIdType k = 0; k < n; ++k) {
        double p[3];
        data.GetPoint(ids[k], p);
        out.push_back({p[0], p[1]});
    }
    return out;
}

double cell_value(vtkPolyData& data, const char* name, vtkIdType c, int component = 0) {
    vtkDataArray* a = data.GetCellData()->GetArray(name);
    EXPECT_NE(a, nullptr) << name;
    return a ? a->GetComponent(c, component) : std::nan("");
}

/// Area lost by the study's trimer outline (three discs of radius r, centres at d from the
/// centroid, 120 degrees apart) drawn with `segments` chords per circle, derived by hand: each
/// disc's neighbours lie at 150 and 210 degrees seen from its centre, at L = d sqrt(3), and
/// cover the half-angle h = acos(L / 2r) around those directions; the uncovered arc spans
/// 2 pi - pi/3 - 2h when the two covered intervals overlap (h > pi/6), else 2 pi - 4h. The arc
/// is cut into k = ceil(span n / 2 pi) equal chords of angle delta, each cutting off the circular
/// segment r^2 (delta - sin delta) / 2.
double trimer_outline_loss(double d, double r, int segments) {
    const double h = std::acos(d * std::sqrt(3.0) / (2.0 * r));
    const double span = h > pi / 6 ? 2 * pi - pi / 3 - 2 * h : 2 * pi - 4 * h;
    const double k = std::ceil(span * segments / (2 * pi) - 1e-9);
    const double delta = span / k;
    return 3.0 * k * r * r * (delta - std::sin(delta)) / 2.0;
}

TEST(VtkDumpOutline, CellAreasEqualGrainAreas) {
    TempDir dir;
    Scene s;
    s.box(0, 40, 0, 40);
    const int square = s.sim.shapes.add_polygon("square", {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}});
    const int triangle = s.sim.shapes.add_polygon("triangle", {{0, 0}, {3, 0}, {0, 2}});
    const int trimer = s.sim.shapes.add_trimer("trimer", 0.3);
    const int disc = s.disc_shape();
    struct Placed {
        int shape;
        double size, angle;
    };
    const std::vector<Placed> grains = {
        {square, 1.0, 0.0}, {square, 0.5, 0.7}, {triangle, 1.3, 2.0}, {disc, 1.0, 0.0},
        {disc, 0.25, 1.0},  {trimer, 1.0, 0.0}, {trimer, 2.0, -1.1}};
    for (std::size_t k = 0; k < grains.size(); ++k)
        s.grain(grains[k].shape, {5.0 + 5.0 * static_cast<double>(k), 20.0}, grains[k].size,
                grains[k].angle);
    const int segments = 24;
    VtkDump& dump = add_vtk_dump(
        s, "d", "1 " + dir.file("a.*.vtp") + " precision float64 segments 24 fields grains");
    s.sim.init();
    dump.write();
    dump.finish(); // the writer thread is done: the files are whole

    auto data = read_vtp(dump.file_for_step(VtkDump::grains_block, 0));
    vtkCellArray* polys = data->GetPolys();
    ASSERT_EQ(polys->GetNumberOfCells(), static_cast<vtkIdType>(grains.size()));
    // Points: 4 + 4 + 3 vertices, `segments` per disc, the trimer's chords per copy.
    const auto tg = trimer_geometry(0.3);
    const double h = std::acos(tg.d * std::sqrt(3.0) / (2.0 * tg.r));
    const double chords = std::ceil((2 * pi - pi / 3 - 2 * h) * segments / (2 * pi) - 1e-9);
    EXPECT_EQ(data->GetNumberOfPoints(), static_cast<vtkIdType>(11 + 2 * segments + 6 * chords));
    for (std::size_t k = 0; k < grains.size(); ++k) {
        const auto c = static_cast<vtkIdType>(k);
        const auto loop = cell_points(*data, *polys, c);
        const double area = signed_area(loop);
        const double s2 = grains[k].size * grains[k].size;
        const ShapeInfo& shape = s.sim.shapes[grains[k].shape];
        double expected = s2 * shape.area;
        if (grains[k].shape == disc) expected = s2 * 0.5 * segments * std::sin(2 * pi / segments);
        if (grains[k].shape == trimer) {
            expected = s2 * (shape.area - trimer_outline_loss(tg.d, tg.r, segments));
            // The trimer's exact union area (doc/model/shapes.md) is already inside shape.area; the
            // loss is a few tenths of a percent at 24 segments, so a wrong chord count shows.
            EXPECT_GT(s2 * shape.area - area, 1e-3 * s2 * shape.area);
        }
        EXPECT_NEAR(area, expected, 1e-12 * expected) << "grain " << k;
        if (grains[k].shape != trimer) {
            // Outline centroid = grain centre (polygons are recentred; discs by symmetry).
            Vec2 centroid;
            double a6 = 0;
            for (std::size_t m = 0; m < loop.size(); ++m) {
                const Vec2 p = loop[m], q = loop[(m + 1) % loop.size()];
                centroid += cross(p, q) * (p + q);
                a6 += 3.0 * cross(p, q);
            }
            centroid = (1.0 / a6) * centroid;
            EXPECT_NEAR(centroid.x, s.sim.grains.x[k].x, 1e-10);
            EXPECT_NEAR(centroid.y, s.sim.grains.x[k].y, 1e-10);
        }
        EXPECT_EQ(cell_value(*data, "id", c), static_cast<double>(k + 1));
        EXPECT_EQ(cell_value(*data, "shape", c), grains[k].shape);
    }
    // Orientation: the rotated square's first vertex is R(0.7) 0.5 v0 from its centre.
    const auto sq = cell_points(*data, *polys, 1);
    const Vec2 v0 = s.sim.shapes.vertex[static_cast<std::size_t>(s.sim.shapes[square].first)];
    EXPECT_NEAR(std::abs(v0.x), 1.0, 1e-12); // a corner of the square
    const double c7 = std::cos(0.7), s7 = std::sin(0.7);
    EXPECT_NEAR(sq[0].x - 10.0, 0.5 * (c7 * v0.x - s7 * v0.y), 1e-12);
    EXPECT_NEAR(sq[0].y - 20.0, 0.5 * (s7 * v0.x + c7 * v0.y), 1e-12);
}

TEST(VtkDumpOutline, DiscAndClumpErrorFallsAsSegmentsSquared) {
    // Relative area error of an inscribed n-gon: 1 - sin(x)/x ~ x^2/6, x = 2 pi/n.
    Shapes shapes;
    const int disc = shapes.add_disc("disc");
    const int trimer = shapes.add_trimer("trimer", 0.4);
    for (int n : {8, 32, 128}) {
        const double x = 2 * pi / n;
        const double disc_err = 1.0 - signed_area(shape_outline(shapes, disc, n)[0]) / pi;
        EXPECT_NEAR(disc_err, 1.0 - std::sin(x) / x, 1e-14);
        EXPECT_LT(disc_err, x * x / 6.0);
        const auto loops = shape_outline(shapes, trimer, n);
        ASSERT_EQ(loops.size(), 1u);
        const double trimer_err = 1.0 - signed_area(loops[0]) / shapes[trimer].area;
        // Each chord of angle <= x loses at most x^2/6 of its own sector: the bound holds.
        EXPECT_GT(trimer_err, 0.0);
        EXPECT_LT(trimer_err, x * x / 6.0);
    }
}

TEST(VtkDumpOutline, LoopsOfASeparatedClumpAreBridgedIntoOneCell) {
    TempDir dir;
    Scene s;
    s.box(0, 20, 0, 20);
    // Two members that do not touch: the outline has two loops, the cell one area.
    const int pair = s.sim.shapes.add_clump("apart", {{-2, 0}, {2, 0}}, {1.0, 0.5});
    s.grain(pair, {10, 10}, 1.0);
    VtkDump& dump = add_vtk_dump(
        s, "d", "1 " + dir.file("b.*.vtp") + " precision float64 segments 16 fields grains");
    s.sim.init();
    dump.write();
    dump.finish();
    auto data = read_vtp(dump.file_for_step(VtkDump::grains_block, 0));
    ASSERT_EQ(data->GetPolys()->GetNumberOfCells(), 1);
    const double expected = 8.0 * std::sin(2 * pi / 16) * (1.0 + 0.25);
    EXPECT_NEAR(signed_area(cell_points(*data, *data->GetPolys(), 0)), expected, 1e-12);
}

/// Two discs of radius 1 overlapping by 0.1, the second resting on the floor with overlap 0.05,
/// no motion: every contact force is kn h (the dashpot sees no velocity).
struct ContactScene {
    Scene s;
    explicit ContactScene(bool all_walls = true) {
        s.box(0, 10, 0, 10, all_walls);
        if (!all_walls) s.walls_only({ylo});
        s.pair("kn 1e6 mu 0.5 damping 0.1");
        s.disc({3.0, 0.95 + 1.9}, 1.0);
        s.disc({3.0, 0.95}, 1.0);
        s.disc({8.0, 5.0}, 1.0, 1.0, {0.5, -0.25}, 3.0); // alone, moving
        s.integrator("verlet");
        s.dt(1e-5);
    }
};

TEST(VtkDumpContacts, ForcesTypesAndEndpointsMatchTheContactTable) {
    TempDir dir;
    ContactScene scene;
    Scene& s = scene.s;
    VtkDump& dump = add_vtk_dump(s, "d", "1 " + dir.file("c.*.vtp") + " precision float64");
    EXPECT_TRUE(dump.needs_contacts());
    s.setup(); // records the table: the dump asked for it
    ASSERT_EQ(s.sim.contacts.points.size(), 2u);
    dump.write();
    dump.finish();

    auto c = read_vtp(dump.file_for_step(VtkDump::contacts_block, 0));
    ASSERT_EQ(c->GetLines()->GetNumberOfCells(), 2);
    // Two points per line, each carrying its line's fn for the Tube filter.
    EXPECT_EQ(c->GetNumberOfPoints(), 4);
    for (vtkIdType q = 0; q < 4; ++q)
        EXPECT_EQ(c->GetPointData()->GetScalars()->GetComponent(q, 0), cell_value(*c, "fn", q / 2));
    int wall_cells = 0;
    for (vtkIdType k = 0; k < 2; ++k) {
        const auto ends = cell_points(*c, *c->GetLines(), k);
        ASSERT_EQ(ends.size(), 2u);
        const bool wall = cell_value(*c, "wall", k) >= 0;
        wall_cells += wall ? 1 : 0;
        const double h = wall ? 0.05 : 0.1;
        EXPECT_NEAR(cell_value(*c, "fn", k), 1e6 * h, 1e-6 * 1e6 * h);
        EXPECT_NEAR(cell_value(*c, "overlap", k), h, 1e-12);
        EXPECT_NEAR(cell_value(*c, "ft", k), 0.0, 1e-9);
        EXPECT_EQ(cell_value(*c, "sliding", k), 0.0);
        EXPECT_EQ(cell_value(*c, "type", k), 0.0);           // disc points
        EXPECT_EQ(cell_value(*c, "class", k), wall ? 6 : 0); // (i): one point, or a wall
        EXPECT_NEAR(std::abs(cell_value(*c, "normal", k, 1)), 1.0, 1e-12); // vertical
        EXPECT_NEAR(std::abs(cell_value(*c, "force", k, 1)), 1e6 * h, 1e-6 * 1e6 * h);
        if (wall) {
            EXPECT_EQ(cell_value(*c, "wall", k), ylo);
            EXPECT_EQ(cell_value(*c, "id2", k), 0.0);
            EXPECT_NEAR(ends[0].y, 0.95, 1e-12); // from the centre of grain 2 ...
            EXPECT_NEAR(ends[1].y, 0.0, 0.05);   // ... to the contact point on the floor
        } else {
            EXPECT_NEAR(std::abs(ends[0].y - ends[1].y), 1.9, 1e-12); // centre to centre
            EXPECT_EQ(cell_value(*c, "id1", k) + cell_value(*c, "id2", k), 3.0);
        }
    }
    EXPECT_EQ(wall_cells, 1);

    auto g = read_vtp(dump.file_for_step(VtkDump::grains_block, 0));
    ASSERT_EQ(g->GetPolys()->GetNumberOfCells(), 3);
    EXPECT_EQ(cell_value(*g, "contacts", 0), 1.0);
    EXPECT_EQ(cell_value(*g, "contacts", 1), 2.0);
    EXPECT_EQ(cell_value(*g, "contacts", 2), 0.0);
    EXPECT_EQ(cell_value(*g, "velocity", 2, 0), 0.5);
    EXPECT_EQ(cell_value(*g, "velocity", 2, 1), -0.25);
    EXPECT_EQ(cell_value(*g, "angular_velocity", 2), 3.0);
    EXPECT_EQ(cell_value(*g, "rotation", 2), 0.0);

    auto w = read_vtp(dump.file_for_step(VtkDump::walls_block, 0));
    ASSERT_EQ(w->GetLines()->GetNumberOfCells(), 4);
    for (vtkIdType k = 0; k < 4; ++k) {
        const int side = static_cast<int>(cell_value(*w, "side", k));
        const double f = side == ylo ? 1e6 * 0.05 : 0.0;
        EXPECT_NEAR(cell_value(*w, "force", k), f, 1e-6 * 1e6 * 0.05) << side;
        EXPECT_NEAR(cell_value(*w, "stress", k), f / 10.0, 1e-6 * 1e6 * 0.05) << side;
        EXPECT_EQ(cell_value(*w, "contacts", k), side == ylo ? 1.0 : 0.0);
        const auto ends = cell_points(*w, *w->GetLines(), k);
        EXPECT_NEAR(norm(ends[1] - ends[0]), 10.0, 1e-12); // spans the box
    }
}

TEST(VtkDumpContacts, RotationSinceTheFirstSnapshotAndGroupSelection) {
    TempDir dir;
    ContactScene scene;
    Scene& s = scene.s;
    s.group("moving", {2});
    VtkDump& dump =
        add_vtk_dump(s, "d", "1 " + dir.file("r.*.vtp") + " fields grains contacts", "moving");
    s.setup();
    dump.write();
    dump.finish();
    s.step(100);
    dump.write();
    dump.finish();
    auto g = read_vtp(dump.file_for_step(VtkDump::grains_block, 100));
    ASSERT_EQ(g->GetPolys()->GetNumberOfCells(), 1); // only the group
    EXPECT_EQ(cell_value(*g, "id", 0), 3.0);
    // A free disc turns at omega = 3 rad/s: 100 steps of 1e-5 s give 3e-3 rad (float32 data).
    EXPECT_NEAR(cell_value(*g, "rotation", 0), 3.0 * 100 * 1e-5, 1e-7);
    auto c = read_vtp(dump.file_for_step(VtkDump::contacts_block, 100));
    EXPECT_EQ(c->GetLines()->GetNumberOfCells(), 0); // the group's grain touches nothing
    EXPECT_FALSE(fs::exists(dump.file_for_step(VtkDump::walls_block, 100)));
}

TEST(VtkDumpFiles, DefaultsAreFloat32ZlibAppendedRaw) {
    TempDir dir;
    ContactScene scene;
    VtkDump& dump = add_vtk_dump(scene.s, "d", "1 " + dir.file("f.*.vtp") + " pad 6");
    scene.s.setup();
    dump.write();
    dump.finish();
    const fs::path file = dump.file_for_step(VtkDump::grains_block, 0);
    EXPECT_EQ(file.filename().string(), "f_grains.000000.vtp");
    std::ifstream in(file, std::ios::binary);
    std::string head(400, '\0');
    in.read(head.data(), 400);
    EXPECT_NE(head.find("compressor=\"vtkZLibDataCompressor\""), std::string::npos) << head;
    auto g = read_vtp(file);
    EXPECT_EQ(g->GetPoints()->GetDataType(), VTK_FLOAT);
    EXPECT_EQ(g->GetCellData()->GetArray("velocity")->GetDataType(), VTK_FLOAT);
    EXPECT_DOUBLE_EQ(g->GetFieldData()->GetArray("TimeValue")->GetComponent(0, 0), 0.0);
}

/// The collection parsed as XML: (timestep, file) of every DataSet.
std::vector<std::pair<double, std::string>> parse_pvd(const fs::path& file) {
    auto parser = vtkSmartPointer<vtkXMLDataParser>::New();
    parser->SetFileName(file.c_str());
    EXPECT_EQ(parser->Parse(), 1) << file;
    vtkXMLDataElement* root = parser->GetRootElement();
    std::vector<std::pair<double, std::string>> out;
    if (!root) return out;
    EXPECT_STREQ(root->GetAttribute("type"), "Collection");
    vtkXMLDataElement* collection = root->FindNestedElementWithName("Collection");
    EXPECT_NE(collection, nullptr);
    if (!collection) return out;
    for (int k = 0; k < collection->GetNumberOfNestedElements(); ++k) {
        vtkXMLDataElement* e = collection->GetNestedElement(k);
        EXPECT_STREQ(e->GetName(), "DataSet");
        double t = 0;
        EXPECT_EQ(e->GetScalarAttribute("timestep", t), 1);
        out.push_back({t, e->GetAttribute("file")});
    }
    return out;
}

TEST(VtkDumpFiles, CollectionListsEverySnapshotAndStaysValidAfterEachDump) {
    TempDir dir;
    ContactScene scene;
    Scene& s = scene.s;
    VtkDump& dump = add_vtk_dump(s, "d", "1 " + dir.file("series/run.*.vtp"));
    s.setup();
    const int dumps = 5, between = 20;
    for (int k = 0; k < dumps; ++k) {
        if (k > 0) s.step(between);
        dump.write();
        dump.finish();
        // After each dump, as a killed run would leave it: every block's collection parses,
        // lists every snapshot so far with its real time, and each listed file reads back.
        for (int b = 0; b < VtkDump::block_count; ++b) {
            const auto block = static_cast<VtkDump::Block>(b);
            if (!dump.writes(block)) continue; // strain: no s2 compute here
            const fs::path pvd = dump.collection(block).path();
            EXPECT_EQ(pvd.filename().string(),
                      std::string("run_") + VtkDump::block_names[b] + ".pvd");
            const auto entries = parse_pvd(pvd);
            ASSERT_EQ(entries.size(), static_cast<std::size_t>(k + 1));
            for (int m = 0; m <= k; ++m) {
                EXPECT_NEAR(entries[m].first, m * between * 1e-5, 1e-15);
                EXPECT_EQ(entries[m].second,
                          dump.file_for_step(block, m * between).filename().string());
                auto data = read_vtp(pvd.parent_path() / entries[m].second);
                EXPECT_NEAR(data->GetFieldData()->GetArray("TimeValue")->GetComponent(0, 0),
                            m * between * 1e-5, 1e-15);
            }
        }
        for (const auto& e : fs::directory_iterator(dir.path / "series")) {
            const std::string name = e.path().filename().string();
            EXPECT_NE(name.front(), '.') << "temporary file left: " << name;
            EXPECT_TRUE(e.path().extension() == ".pvd" || e.path().extension() == ".vtp") << name;
        }
    }
    std::size_t files = 0;
    for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir.path / "series")) ++files;
    EXPECT_EQ(files, static_cast<std::size_t>(3 * dumps + 3));
}

TEST(VtkDumpStrain, TrianglesCarryTheDeviatoricStrainOfAHomogeneousShear) {
    TempDir dir;
    Scene s;
    s.box(0, 20, 0, 20);
    for (int i = 0; i < 5; ++i)
        for (int j = 0; j < 5; ++j)
            s.disc({2.0 + 3.0 * i + 0.1 * ((7 * i + 3 * j) % 5),
                    2.0 + 3.0 * j + 0.13 * ((3 * i + 5 * j) % 4)},
                   0.5);
    auto compute = ComputeRegistry::instance().get("s2", "compute style")(s.sim, "s2", "all", {});
    auto& s2 = dynamic_cast<S2Compute&>(*compute);
    s.sim.add_compute(std::move(compute));
    VtkDump& dump = add_vtk_dump(s, "d", "1 " + dir.file("s.*.vtp") + " s2 c_s2 precision float64");
    EXPECT_TRUE(dump.writes(VtkDump::strain_block));
    s.sim.init();
    std::vector<Vec2> before = s.sim.grains.x;
    // Simple shear u = (gamma y, 0): eps_xy = gamma / 2, so I_d = gamma in every triangle.
    const double gamma = 0.01;
    for (auto& x : s.sim.grains.x) x.x += gamma * x.y;
    ++s.sim.serial;
    dump.write();
    dump.finish();
    auto data = read_vtp(dump.file_for_step(VtkDump::strain_block, 0));
    const auto triangles = static_cast<vtkIdType>(s2.triangles().size());
    ASSERT_GE(triangles, 32); // 25 points, 16 on the hull: 2 n - h - 2 = 32 for a Delaunay mesh
    EXPECT_EQ(data->GetPolys()->GetNumberOfCells(), triangles);
    EXPECT_EQ(data->GetNumberOfPoints(), 25);
    for (vtkIdType c = 0; c < triangles; ++c)
        EXPECT_NEAR(cell_value(*data, "I_d", c), gamma, 1e-12) << c;
    vtkDataArray* u = data->GetPointData()->GetArray("displacement");
    vtkDataArray* id = data->GetPointData()->GetArray("id");
    ASSERT_TRUE(u && id);
    for (vtkIdType q = 0; q < 25; ++q) {
        const Vec2 x0 = before[static_cast<std::size_t>(id->GetComponent(q, 0)) - 1];
        EXPECT_NEAR(u->GetComponent(q, 0), gamma * x0.y, 1e-12);
        EXPECT_NEAR(u->GetComponent(q, 1), 0.0, 1e-12);
    }
    // The other blocks are still written by default.
    EXPECT_TRUE(fs::exists(dump.file_for_step(VtkDump::grains_block, 0)));
}

TEST(VtkDumpStrain, StrainWithoutAnS2ComputeIsAnInputError) {
    Scene s;
    s.box(0, 1, 0, 1);
    VtkDump& dump = add_vtk_dump(s, "d", "1 out.*.vtp fields grains strain");
    EXPECT_THROW(s.sim.init(), InputError);
    dump.modify(words("s2 c_missing"));
    try {
        s.sim.init();
        ADD_FAILURE() << "no error";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("c_missing"), std::string::npos) << e.what();
    }
}

TEST(VtkDumpInput, BadArgumentsNameTheWord) {
    Scene s;
    s.box(0, 1, 0, 1);
    auto make = [&](const std::string& a) {
        return DumpRegistry::instance().get("vtk", "dump style")(s.sim, "d", "all", words(a));
    };
    auto message = [&](const std::string& a) {
        try {
            make(a);
        } catch (const InputError& e) {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    EXPECT_NE(message("10 out.vtp").find("'out.vtp'"), std::string::npos);
    EXPECT_NE(message("10 out.*.vtu").find("'out.*.vtu'"), std::string::npos);
    EXPECT_NE(message("10 out.*.vtp colour red").find("'colour'"), std::string::npos);
    EXPECT_NE(message("10 out.*.vtp segments 2").find("'2'"), std::string::npos);
    EXPECT_NE(message("10 out.*.vtp precision half").find("'half'"), std::string::npos);
    EXPECT_NE(message("10 out.*.vtp fields strains").find("'strains'"), std::string::npos);
    EXPECT_NE(message("10 out.*.vtp segments").find("'segments'"), std::string::npos);
    auto dump = make("10 out.*.vtp");
    EXPECT_THROW(dump->modify(words("compression brotli")), InputError);
    EXPECT_NO_THROW(dump->modify(words("compression off level 9 segments 64 pad 8")));
    EXPECT_NO_THROW(dump->modify(words("compression zlib-classic")));
}

} // namespace
} // namespace granula::test
