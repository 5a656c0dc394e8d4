#pragma once
// Smoothing where the noise is thicker than the sampling (issue 3, "Noise"). The convection stops
// at the first Gabriel facets it meets, so on a noise band several samples thick the surface runs
// over the band's outer samples: out->ref distances of about 1.4 deviations against the 0.8 of a
// surface through the band's middle. Each vertex goes instead to the least-squares plane of its k
// nearest samples (the band's middle there), unless that could turn one of its triangles over.
//
// Both steps are local, so that a stream can take them vertex by vertex as the in-core run does:
// a vertex's target needs its k nearest samples within a radius, its move the targets of its
// neighbours and, in the second pass, their first-pass answers.
#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

#include "convect/core/geometry_types.hpp"
#include "convect/core/local_density.hpp"

namespace convect::core {

/// k for the smoothing's planes when it is on (measured: 24 of the thinned samples, see README
/// "Smoothing").
constexpr int kDefaultSmoothingNeighbours = 24;
/// The planes take the k nearest samples within this many thinning spacings (--min-spacing) of
/// the vertex: 24 thinned samples lie within about 3. A bound known ahead, so that a stream knows
/// when a vertex's samples have all arrived and which ones it may forget.
constexpr double kSmoothingRadiusSpacings = 5;

/// The least-squares plane through some points: their centroid, the direction in which they
/// spread least, and the root mean square of their distances to the plane.
struct PlaneFit {
  Vec3 centroid, normal;
  double spread = 0;
};
/// That plane of `nearest`; none when there are fewer than three or they span no single plane
/// (collinear, or spread alike in every direction).
std::optional<PlaneFit> fit_plane(const std::vector<Vec3>& nearest);
/// The point of `plane` nearest to `v`.
inline Vec3 project(const Vec3& v, const PlaneFit& plane) {
  return sub(v, scale(plane.normal, dot(sub(v, plane.centroid), plane.normal)));
}

/// The point of the least-squares plane through `nearest` nearest to `v` (fit_plane); `v` itself
/// where there is no such plane.
Vec3 plane_fit_projection(const Vec3& v, const std::vector<Vec3>& nearest);

/// The planes' radius for samples thinned to `spacing` (kSmoothingRadiusSpacings of it). Throws
/// InvalidInput when they were not thinned (spacing 0): there is nothing to measure it by.
double smoothing_radius(double spacing);

/// The k nearest samples to `v` within `radius` (those at that distance included), nearest first
/// as KNearest::nearest orders them: the points a vertex's plane is fitted to. The samples are
/// the points of `trees`, disjoint sets (a stream's slices; in-core, one tree).
std::vector<Vec3> nearest_within(const std::vector<const KNearest*>& trees, const Vec3& v, int k, double radius);

/// Where a vertex may be while a move is decided.
enum class Corner : std::uint8_t {
  before,  // at its position
  target,  // at its target
  either,  // either one: not known yet
};

/// True when moving vertex `v` from before(v) to target(v) turns none of `fan`, the triangles
/// around it (each containing v, in its oriented order), over against its normal with every
/// corner at its position: its normal then has a positive dot product with that one, whatever
/// the corners `where` calls `either` do. A triangle without area before never allows it.
bool may_move(std::uint32_t v, const std::vector<Triangle>& fan, const std::function<Vec3(std::uint32_t)>& before,
              const std::function<Vec3(std::uint32_t)>& target, const std::function<Corner(std::uint32_t)>& where);

/// The smoothing's two passes for one vertex `v` (its triangles `fan`). First: v moves whatever
/// its neighbours do. Second, for a vertex the first did not move: v moves with the first pass's
/// movers (`first(u)`) at their targets and the others either way. A vertex already at its
/// target moves in neither.
bool moves_in_first_pass(std::uint32_t v, const std::vector<Triangle>& fan, const std::function<Vec3(std::uint32_t)>& before,
                         const std::function<Vec3(std::uint32_t)>& target);
bool moves_in_second_pass(std::uint32_t v, const std::vector<Triangle>& fan, const std::function<Vec3(std::uint32_t)>& before,
                          const std::function<Vec3(std::uint32_t)>& target, const std::function<bool(std::uint32_t)>& first);

struct SmoothingCounts {
  std::uint64_t moved = 0;  // vertices at their targets
  std::uint64_t held = 0;   // vertices left where they were: a move could have turned a triangle over
};

/// Moves the vertices of `triangles` (ids into `positions`) to their targets, those the first
/// pass moves and then those the second does. No triangle turns over (each that has a mover was checked by it
/// in the configuration that results). `target(id)` is asked once per vertex, from two threads
/// at once.
SmoothingCounts smooth_vertices(const std::vector<Triangle>& triangles, const std::function<Vec3(std::uint32_t)>& target,
                                std::vector<Vec3>& positions);

}  // namespace convect::core
