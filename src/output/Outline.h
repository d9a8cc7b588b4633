#pragma once
// The true outline of a grain shape as closed polygonal loops (unit scale, body frame), for
// output. A polygon is its own vertices. A disc or a clump is the boundary of the union of its
// member discs: the arcs of each disc not covered by the others, chained end to start, each arc
// cut into chords with at most 2 pi / segments of angle per chord and vertices exactly on the
// circles (so the loop lies inside the true shape and loses, per chord of angle d on a disc of
// radius r, the circular segment r^2 (d - sin d) / 2).
#include "core/Vec2.h"

#include <span>
#include <vector>

namespace granula {

class Shapes;

/// Closed loops of the boundary of a union of discs: outer boundaries counter-clockwise (positive
/// signed area), holes clockwise. A disc alone gives one loop of `segments` vertices starting at
/// angle 0. Discs inside another disc and duplicated discs add nothing.
std::vector<std::vector<Vec2>> union_of_discs_outline(std::span<const Vec2> centres,
                                                      std::span<const double> radii, int segments);

/// Outline loops of row `shape` of the shape table (polygons: one loop of its vertices).
std::vector<std::vector<Vec2>> shape_outline(const Shapes& shapes, int shape, int segments);

/// Signed area of a closed polygon (shoelace), positive when counter-clockwise.
double signed_area(std::span<const Vec2> loop);

} // namespace granula
