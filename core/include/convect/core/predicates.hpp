#pragma once
// Geometric predicates of the convection (paper 000 section 3.1, Definition 3).
#include "convect/core/delaunay.hpp"

namespace convect::core {

/// True when `d` lies strictly inside the diametral sphere of triangle (a, b, c), the smallest
/// sphere through its three vertices. For a facet of a Delaunay cell whose fourth vertex is d,
/// this is the oriented Gabriel test: the half-ball on d's side holds a sample point exactly when
/// it holds d. Exact: evaluated in double with a certified error bound, falling back to CGAL's
/// exact side_of_bounded_sphere when the sign is uncertain. (a, b, c) must not be collinear.
bool in_diametral_sphere(const Point& a, const Point& b, const Point& c, const Point& d);

}  // namespace convect::core
