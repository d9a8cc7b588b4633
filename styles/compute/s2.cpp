// compute s2: shear-localisation indicator from a Delaunay triangulation of grain centres
// (definition in s2.h).
#include "styles/compute/s2.h"

#include "core/Binary.h"
#include "run/Simulation.h"

#include <vtkCellArray.h>
#include <vtkDelaunay2D.h>
#include <vtkIdList.h>
#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>

#include <algorithm>
#include <cmath>

namespace granula {

S2Compute::S2Compute(Simulation& sim, const std::string& id, const std::string& group,
                     const Args& args)
    : Compute(sim, id, group), bit_(sim.groups.bit(group)) {
    if (!args.empty()) unknown_keyword(args[0], "compute s2", "(none)");
    take_reference();
}

void S2Compute::init() {
    bit_ = sim_.groups.bit(group_);
    computed_ = -1;
    if (!have_reference_) take_reference();
}

void S2Compute::modify(const Args& args) {
    if (args.size() == 1 && args[0] == "reference") {
        take_reference();
        ++sim_.serial; // the cached results of this step describe the old reference
        return;
    }
    if (args.empty()) throw InputError("compute_modify " + id_ + ": missing keyword");
    unknown_keyword(args[0], "compute_modify (compute s2)", "reference");
}

void S2Compute::take_reference() {
    const Grains& g = sim_.grains;
    tags_.clear();
    reference_.clear();
    for (std::size_t r = 0; r < g.count(); ++r)
        if (g.mask[r] & bit_) {
            tags_.push_back(g.tag[r]);
            reference_.push_back(g.x[r]);
        }
    triangles_.clear();
    inverse_.clear();
    computed_ = -1;
    have_reference_ = !tags_.empty();
    if (have_reference_) triangulate();
}

void S2Compute::triangulate() {
    if (reference_.size() < 3) return;
    double xlo = reference_[0].x, xhi = xlo, ylo = reference_[0].y, yhi = ylo;
    for (const Vec2& p : reference_) {
        xlo = std::min(xlo, p.x);
        xhi = std::max(xhi, p.x);
        ylo = std::min(ylo, p.y);
        yhi = std::max(yhi, p.y);
    }
    vtkNew<vtkPoints> points;
    points->SetDataTypeToDouble();
    points->SetNumberOfPoints(static_cast<vtkIdType>(reference_.size()));
    for (std::size_t k = 0; k < reference_.size(); ++k)
        points->SetPoint(static_cast<vtkIdType>(k), reference_[k].x, reference_[k].y, 0.0);
    vtkNew<vtkPolyData> input;
    input->SetPoints(points);
    vtkNew<vtkDelaunay2D> delaunay;
    delaunay->SetInputData(input);
    delaunay->SetTolerance(1e-12); // keep every centre: grains are never that close
    delaunay->Update();
    vtkPolyData* mesh = delaunay->GetOutput();
    vtkCellArray* polys = mesh->GetPolys();
    // Collinear corners: no strain can be measured on them (the edge matrix is singular).
    const double tiny = 1e-12 * (xhi - xlo) * (yhi - ylo);
    vtkNew<vtkIdList> cell;
    polys->InitTraversal();
    while (polys->GetNextCell(cell)) {
        if (cell->GetNumberOfIds() != 3) continue;
        std::array<int, 3> t{static_cast<int>(cell->GetId(0)), static_cast<int>(cell->GetId(1)),
                             static_cast<int>(cell->GetId(2))};
        const Vec2 a = reference_[t[1]] - reference_[t[0]];
        const Vec2 b = reference_[t[2]] - reference_[t[0]];
        const double det = cross(a, b);
        if (std::abs(det) <= tiny) continue;
        if (det < 0) { // counter-clockwise, for dumps that draw them
            std::swap(t[1], t[2]);
            inverse_.push_back({a.y / -det, -a.x / -det, -b.y / -det, b.x / -det});
        } else {
            inverse_.push_back({b.y / det, -b.x / det, -a.y / det, a.x / det});
        }
        triangles_.push_back(t);
    }
}

const std::vector<Vec2>& S2Compute::current_positions() {
    const Grains& g = sim_.grains;
    int max_tag = 0;
    for (int t : g.tag) max_tag = std::max(max_tag, t);
    row_of_tag_.assign(static_cast<std::size_t>(max_tag) + 1, -1);
    for (std::size_t r = 0; r < g.count(); ++r) row_of_tag_[g.tag[r]] = static_cast<int>(r);
    current_.resize(tags_.size());
    for (std::size_t k = 0; k < tags_.size(); ++k) {
        const int t = tags_[k];
        const int r = t <= max_tag ? row_of_tag_[t] : -1;
        if (r < 0)
            throw RunError("Compute s2 '" + id_ + "': grain " + std::to_string(t) +
                           " of the reference state no longer exists; take a new reference "
                           "(compute_modify " +
                           id_ + " reference)");
        current_[k] = g.x[r];
    }
    return current_;
}

void S2Compute::update() {
    if (computed_ == sim_.serial) return;
    computed_ = sim_.serial;
    const std::vector<Vec2>& now = current_positions();
    deviatoric_.resize(triangles_.size());
    for (std::size_t k = 0; k < triangles_.size(); ++k) {
        const auto& t = triangles_[k];
        const Vec2 u0 = now[t[0]] - reference_[t[0]];
        const Vec2 du1 = (now[t[1]] - reference_[t[1]]) - u0;
        const Vec2 du2 = (now[t[2]] - reference_[t[2]]) - u0;
        // With [dX1 dX2] in the columns of E: G = [du1 du2] E^-1, inverse_ holds E^-1 row-major.
        const auto& m = inverse_[k];
        const double gxx = du1.x * m[0] + du2.x * m[2];
        const double gxy = du1.x * m[1] + du2.x * m[3];
        const double gyx = du1.y * m[0] + du2.y * m[2];
        const double gyy = du1.y * m[1] + du2.y * m[3];
        const double exy = 0.5 * (gxy + gyx);
        deviatoric_[k] = std::sqrt((gxx - gyy) * (gxx - gyy) + 4.0 * exy * exy);
    }
    s2_ = s2_index(deviatoric_);
    double sum = 0.0;
    for (double d : deviatoric_) sum += d;
    mean_ = deviatoric_.empty() ? 0.0 : sum / static_cast<double>(deviatoric_.size());
}

double S2Compute::s2_index(const std::vector<double>& deviatoric) {
    double sum = 0.0, sum2 = 0.0;
    for (double d : deviatoric) {
        sum += d;
        sum2 += d * d;
    }
    if (!(sum2 > 0.0)) return 0.0;
    return sum * sum / (static_cast<double>(deviatoric.size()) * sum2);
}

const std::vector<double>& S2Compute::deviatoric_strain() {
    update();
    return deviatoric_;
}

double S2Compute::compute_scalar() {
    update();
    return s2_;
}

void S2Compute::compute_vector(std::vector<double>& out) {
    update();
    out = {s2_, static_cast<double>(triangles_.size()), mean_};
}

void S2Compute::write_state(BinaryWriter& out) const {
    out.value<std::uint8_t>(have_reference_ ? 1 : 0);
    out.vector(tags_);
    out.vector(reference_);
}

void S2Compute::read_state(BinaryReader& in) {
    have_reference_ = in.value<std::uint8_t>() != 0;
    in.vector(tags_);
    in.vector(reference_);
    triangles_.clear();
    inverse_.clear();
    computed_ = -1;
    if (have_reference_) triangulate();
}

} // namespace granula

GRANULA_COMPUTE("s2", granula::S2Compute);
