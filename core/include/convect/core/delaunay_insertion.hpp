#pragma once
// Building the triangulation from batches of input points.
#include <cstdint>
#include <vector>

#include "convect/core/delaunay.hpp"
#include "convect/core/geometry_types.hpp"
#include "convect/core/progress.hpp"

namespace convect::core {

/// Inserts `points` into `dt` in spatial (Hilbert) order, giving points[i] the id ids[i], or
/// first_id + i when `ids` is null. A point equal to one already present is merged into it, which
/// keeps the smaller id. Returns the number of points merged; appends the vertices it created to
/// `created` when not null. Coordinates must be finite (checked by the callers, which know where
/// the points came from).
std::uint64_t insert_points(Delaunay& dt, const std::vector<Vec3>& points, const std::vector<std::uint32_t>* ids,
                            std::uint32_t first_id, std::vector<Vertex_handle>* created,
                            const ProgressCallback& progress);

/// Throws InvalidInput ("fewer than 4 affinely independent points ...") unless dt has dimension 3.
void require_dimension_3(const Delaunay& dt);

}  // namespace convect::core
