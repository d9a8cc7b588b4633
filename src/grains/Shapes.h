#pragma once
// The shape table: every distinct grain shape once, at unit scale, shared by all grains of that
// shape. A grain of size s has s times the shape's lengths, s^2 its area, s^4 its polar moment.
// Clump members and polygon vertices sit in flat CSR arrays (body frame, centroid at the origin).
#include "core/Vec2.h"

#include <string>
#include <vector>

namespace granula {

enum class ShapeKind { disc, clump, polygon };

struct ShapeInfo {
    std::string name;
    ShapeKind kind = ShapeKind::disc;
    double alpha = 0.0;           ///< (R1 - R2) / R1 for the study's families; 0 for a disc
    double area = 0.0;            ///< exact area at unit scale (union of discs for a clump)
    double polar_moment = 0.0;    ///< integral of r^2 dA about the centroid at unit scale
    double bounding_radius = 0.0; ///< max distance from the centroid to the outline
    double inradius = 0.0;        ///< radius of the largest centred disc inside the shape
    int first = 0, count = 0;     ///< members (disc, clump) or vertices (polygon) in the CSR arrays
};

class Shapes {
public:
    /// A disc of radius 1 (a clump of one).
    int add_disc(const std::string& name);
    /// Discs (body-frame centres and radii); recentred on the union's centroid. Returns the row.
    int add_clump(const std::string& name, std::vector<Vec2> centres, std::vector<double> radii,
                  double alpha = 0.0);
    /// The study's clump of three equal discs with ex-circle radius 1 (doc/model/shapes.md).
    int add_trimer(const std::string& name, double alpha);
    /// A convex polygon (CCW after validation; recentred on its centroid). Throws InputError
    /// naming the shape when it is not strictly convex or degenerate.
    int add_polygon(const std::string& name, std::vector<Vec2> vertices, double alpha = 0.0);
    /// The study's hexagon with ex-circle radius 1: vertices at 120k +- beta (doc/model/shapes.md).
    int add_hexagon(const std::string& name, double alpha);

    int find(const std::string& name) const; ///< -1 when absent
    std::size_t count() const { return info_.size(); }
    const ShapeInfo& operator[](std::size_t row) const { return info_[row]; }
    ShapeInfo& at(std::size_t row) { return info_[row]; }

    // Flat member / vertex arrays (unit scale, body frame).
    std::vector<Vec2> member_centre;
    std::vector<double> member_radius;
    std::vector<Vec2> vertex;
    std::vector<Vec2> edge_normal; ///< outward normal of the edge from vertex k to k+1
    std::vector<double> edge_length;

    /// Largest number of members of any clump shape, or vertices of any polygon shape.
    int max_features() const;
    bool has_kind(ShapeKind kind) const;

    void clear() { *this = Shapes{}; }

private:
    std::vector<ShapeInfo> info_;
};

/// Exact area, centroid and polar moment (about the origin) of a union of discs, by integrating
/// along the union's boundary arcs (Green's theorem): overlaps are never counted twice.
struct AreaMoments {
    double area = 0.0;
    Vec2 centroid;
    double polar_moment = 0.0; ///< about the centroid
};
AreaMoments union_of_discs_moments(const std::vector<Vec2>& centres,
                                   const std::vector<double>& radii);
AreaMoments polygon_moments(const std::vector<Vec2>& vertices);

/// Closed forms of doc/model/shapes.md for the study's trimer at unit ex-circle radius.
struct TrimerGeometry {
    double d, r, inradius;
};
TrimerGeometry trimer_geometry(double alpha);

} // namespace granula
