// compute s2: shear-localisation indicator from a Delaunay triangulation of grain centres
// (definition in s2.h).
#include "styles/compute/s2.h"

#include "core/Binary.h"
#include "run/Simulation.h"

#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_data_structure_2.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <utility>

namespace granula {

namespace {

// Exact predicates: the orientation and in-circle tests never err, so the triangulation is the
// complete Delaunay triangulation of the convex hull, thin boundary triangles included.
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using VertexBase = CGAL::Triangulation_vertex_base_with_info_2<int, Kernel>; // reference row
using FaceBase = CGAL::Triangulation_face_base_with_info_2<int, Kernel>;     // candidate index
using Delaunay =
    CGAL::Delaunay_triangulation_2<Kernel,
                                   CGAL::Triangulation_data_structure_2<VertexBase, FaceBase>>;

/// Smallest interior angle of the triangle abc, in degrees.
double smallest_angle(Vec2 a, Vec2 b, Vec2 c) {
    const auto angle = [](Vec2 apex, Vec2 p, Vec2 q) {
        const Vec2 u = p - apex, v = q - apex;
        return std::atan2(std::abs(cross(u, v)), dot(u, v));
    };
    return std::min({angle(a, b, c), angle(b, c, a), angle(c, a, b)}) * 180.0 / std::numbers::pi;
}

} // namespace

S2Compute::S2Compute(Simulation& sim, const std::string& id, const std::string& group,
                     const Args& args)
    : Compute(sim, id, group), bit_(sim.groups.bit(group)) {
    for (std::size_t k = 0; k < args.size(); k += 2) {
        if (args[k] != "triangles") unknown_keyword(args[k], "compute s2", "triangles");
        if (k + 1 >= args.size())
            throw InputError("compute s2 " + id +
                             ": keyword 'triangles' needs a value (full or "
                             "interior)");
        const std::string& value = args[k + 1];
        if (value == "full")
            rule_ = Rule::full;
        else if (value == "interior")
            rule_ = Rule::interior;
        else
            throw InputError("compute s2 " + id + ": unknown value '" + value +
                             "' of keyword 'triangles' (valid: full, interior)");
    }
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
    if (have_reference_) {
        triangulate();
        sim_.out.both(fmt::format(
            "compute s2 {}: {} Delaunay triangles of {} centres, {} kept (triangles {}), {} "
            "excluded; smallest kept angle {:.3g} deg\n",
            id_, triangles_.size() + excluded_, reference_.size(), triangles_.size(),
            rule_ == Rule::full ? "full" : "interior", excluded_, smallest_kept_));
    }
}

void S2Compute::triangulate() {
    excluded_ = 0;
    smallest_kept_ = 0.0;
    if (reference_.size() < 3) return;
    double xlo = reference_[0].x, xhi = xlo, ylo = reference_[0].y, yhi = ylo;
    for (const Vec2& p : reference_) {
        xlo = std::min(xlo, p.x);
        xhi = std::max(xhi, p.x);
        ylo = std::min(ylo, p.y);
        yhi = std::max(yhi, p.y);
    }
    std::vector<std::pair<Kernel::Point_2, int>> points;
    points.reserve(reference_.size());
    for (std::size_t k = 0; k < reference_.size(); ++k)
        points.emplace_back(Kernel::Point_2(reference_[k].x, reference_[k].y), static_cast<int>(k));
    Delaunay dt;
    dt.insert(points.begin(), points.end()); // coincident centres: the first one is kept
    if (dt.dimension() < 2) {                // all centres on one line: no triangle
        excluded_ = 0;
        return;
    }
    // Every finite face, numbered; infinite faces get -1 (they stand for the outside).
    for (auto f = dt.all_faces_begin(); f != dt.all_faces_end(); ++f) f->info() = -1;
    struct Candidate {
        std::array<int, 3> corners;
        std::array<int, 3> neighbours; // across the edge opposite each corner; -1: outside
        double det, angle;
        bool kept;
    };
    std::vector<Candidate> faces;
    for (auto f = dt.finite_faces_begin(); f != dt.finite_faces_end(); ++f)
        f->info() = static_cast<int>(faces.size()), faces.emplace_back();
    // Collinear corners: no strain can be measured on them (the edge matrix is singular).
    const double tiny = 1e-12 * (xhi - xlo) * (yhi - ylo);
    for (auto f = dt.finite_faces_begin(); f != dt.finite_faces_end(); ++f) {
        Candidate& c = faces[f->info()];
        for (int i = 0; i < 3; ++i) {
            c.corners[i] = f->vertex(i)->info();
            c.neighbours[i] = f->neighbor(i)->info();
        }
        const Vec2 p0 = reference_[c.corners[0]], p1 = reference_[c.corners[1]],
                   p2 = reference_[c.corners[2]];
        c.det = cross(p1 - p0, p2 - p0);
        c.angle = smallest_angle(p0, p1, p2);
        c.kept = std::abs(c.det) > tiny;
    }
    if (rule_ == Rule::interior) {
        // Peel the boundary slivers: a kept face with an edge on the outside of the kept set and
        // a smallest angle below the limit goes, which puts its neighbours on the boundary.
        std::vector<int> queue;
        for (std::size_t k = 0; k < faces.size(); ++k)
            for (int n : faces[k].neighbours)
                if (faces[k].kept && (n < 0 || !faces[n].kept)) {
                    queue.push_back(static_cast<int>(k));
                    break;
                }
        while (!queue.empty()) {
            Candidate& c = faces[queue.back()];
            queue.pop_back();
            if (!c.kept || c.angle >= sliver_angle) continue;
            c.kept = false;
            for (int n : c.neighbours)
                if (n >= 0 && faces[n].kept) queue.push_back(n);
        }
    }
    smallest_kept_ = 180.0;
    for (const Candidate& c : faces) {
        if (!c.kept) {
            ++excluded_;
            continue;
        }
        smallest_kept_ = std::min(smallest_kept_, c.angle);
        std::array<int, 3> t = c.corners;
        const Vec2 a = reference_[t[1]] - reference_[t[0]];
        const Vec2 b = reference_[t[2]] - reference_[t[0]];
        const double det = c.det;
        if (det < 0) { // counter-clockwise, for dumps that draw them
            std::swap(t[1], t[2]);
            inverse_.push_back({a.y / -det, -a.x / -det, -b.y / -det, b.x / -det});
        } else {
            inverse_.push_back({b.y / det, -b.x / det, -a.y / det, a.x / det});
        }
        triangles_.push_back(t);
    }
    if (triangles_.empty()) smallest_kept_ = 0.0;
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
    out = {s2_, static_cast<double>(triangles_.size()), mean_, static_cast<double>(excluded_)};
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
