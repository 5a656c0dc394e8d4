#pragma once
// Refinement with scaffolding points, the bounded regime's way of certifying the cells that a
// lagging decision waits for (paper 001 section 3.2, "Rule"). A scaffolding point is never a
// sample: no output triangle uses one and the convection sees through it
// (core::Convection::openable).
#include <array>
#include <optional>
#include <vector>

#include "convect/core/delaunay.hpp"
#include "convect/streaming/stream_types.hpp"

namespace convect::streaming {

/// The coordinate of p along `a` (as coordinate() for a Vec3).
inline double coordinate(const core::Point& p, Axis a) { return a == Axis::x ? p.x() : a == Axis::y ? p.y() : p.z(); }

/// The box the scaffolding lives in: the stream's box grown by 1% of its diagonal (at least
/// 1e-6 in absolute terms), so that its corners, which are scaffolding from the start, never
/// coincide with a sample and every hull facet of the triangulation faces outside the stream's box.
Box scaffolding_box(const Box& bounds);

/// The eight corners of `box`.
std::array<core::Point, 8> box_corners(const Box& box);

/// How far outside the stream's box the face scaffolding lies: half the scaffolding box's margin.
double face_margin(const Box& bounds);

/// The face scaffolding: points on the faces of the stream's box grown by face_margin() (outside
/// the stream's box, so no sample comes near them, and inside the scaffolding box, off its
/// hull), about `spacing` apart (a grid, each point moved by up to a
/// quarter of the spacing from a hash of its place, so that no four are cocircular), those whose
/// coordinate along `axis` lies in (from, to]. The empty space between the sampled surface and
/// the box then has cells reaching the nearest face, instead of cells
/// reaching the box's far corners, which wait long to be final (README "Face scaffolding").
std::vector<core::Point> face_points(const Box& bounds, Axis axis, double from, double to, double spacing);

/// The paper's refinement point for bad cell `t` (finite): its circumcenter when that lies in
/// `box`; otherwise the circumcenter of a facet of t that the cell's circumcenter sees (lies
/// beyond), when that lies in `box`; otherwise the midpoint of an edge of that facet that the
/// facet's circumcenter sees. nullopt when t is flat (no circumcenter).
std::optional<core::Point> refinement_point(core::Cell_handle t, const Box& box);

/// A second choice for bad cell `t` entered through its facet `entered` (the front waits on t
/// behind that facet), for when the paper's point lies on the front's side, in cells already
/// swept: the point of t's circumsphere's axis normal to the facet halfway between the facet's
/// plane and the sphere, on t's side. It destroys t and stays clear of the front. nullopt when t
/// is flat or the point leaves `box`.
std::optional<core::Point> inner_refinement_point(core::Cell_handle t, int entered, const Box& box);

/// A third choice: t's circumcenter moved along the sweep axis toward the bound, up to `below`
/// (and 0.9 of the circumradius): away from the swept cells behind. nullopt when t is flat, the
/// circumcenter already lies at or past `below`, or the point leaves `box`.
std::optional<core::Point> pole_refinement_point(core::Cell_handle t, double below, Axis axis, const Box& box);

}  // namespace convect::streaming
