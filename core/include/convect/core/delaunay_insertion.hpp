#pragma once
// Building the triangulation from batches of input points.
#include <cstdint>
#include <vector>

#include "convect/core/delaunay.hpp"
#include "convect/core/geometry_types.hpp"
#include "convect/core/progress.hpp"

namespace convect::core {

/// Sees each insertion into a triangulation of dimension 3: the cells the point destroys (its
/// hole), by their facets on the hole's boundary, then the new vertex, whose cells fill the hole
/// (the new cell on a boundary facet (c, i) is c->neighbor(i)->neighbor(j) for the j facing c,
/// read before the insertion).
class HoleObserver {
 public:
  virtual ~HoleObserver() = default;
  /// Before the insertion: facet i of the hole's cell c lies on the hole's boundary.
  virtual void boundary_facet(Cell_handle c, int i) = 0;
  /// After the insertion.
  virtual void inserted(Vertex_handle v) = 0;
};

/// The order insert_points() inserts `points` in: spatial (CGAL's Hilbert sort), as indices.
std::vector<std::uint32_t> spatial_order(const std::vector<Vec3>& points);

/// Inserts `points` into `dt` in spatial (Hilbert) order, giving points[i] the id ids[i], or
/// first_id + i when `ids` is null. A point equal to one already present is merged into it, which
/// keeps the smaller id. Returns the number of points merged; appends the vertices it created to
/// `created` when not null. Coordinates must be finite (checked by the callers, which know where
/// the points came from). `observer`, when given, sees the insertions made in dimension 3.
std::uint64_t insert_points(Delaunay& dt, const std::vector<Vec3>& points, const std::vector<std::uint32_t>* ids,
                            std::uint32_t first_id, std::vector<Vertex_handle>* created,
                            const ProgressCallback& progress, HoleObserver* observer = nullptr);

/// Throws InvalidInput ("fewer than 4 affinely independent points ...") unless dt has dimension 3.
void require_dimension_3(const Delaunay& dt);

}  // namespace convect::core
