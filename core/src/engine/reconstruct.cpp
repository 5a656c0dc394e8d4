#include "convect/core/reconstruct.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>
#include <string>

#include "convect/core/convection.hpp"
#include "convect/core/delaunay_insertion.hpp"
#include "convect/core/error.hpp"
#include "convect/core/manifold_split.hpp"
#include "convect/core/surface_normals.hpp"

namespace convect::core {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

void check_points(const std::vector<Vec3>& points) {
  if (points.size() >= std::numeric_limits<std::uint32_t>::max())
    throw InvalidInput("too many points for one in-core reconstruction: " + std::to_string(points.size()));
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Vec3& p = points[i];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
      throw InvalidInput("point " + std::to_string(i) + " has a non-finite coordinate");
  }
}

}  // namespace

Reconstruction reconstruct(const std::vector<Vec3>& points, const ReconstructionOptions& options) {
  check_points(points);
  Reconstruction result;
  ReconstructionStats& stats = result.stats;
  stats.input_points = points.size();

  auto t0 = Clock::now();
  Delaunay dt;
  stats.duplicates_merged = insert_points(dt, points, nullptr, 0, nullptr, options.progress);
  stats.vertices = dt.number_of_vertices();
  require_dimension_3(dt);
  stats.finite_cells = dt.number_of_finite_cells();
  stats.delaunay_seconds = seconds_since(t0);

  t0 = Clock::now();
  Convection convection(dt, {options.pocket_ratio, options.pocket_k});
  convection.shrink(nullptr, options.progress);
  stats.swept_cells = convection.counts().swept_cells;
  stats.collapses = convection.counts().collapses;
  stats.convection_seconds = seconds_since(t0);

  t0 = Clock::now();
  std::vector<RawTriangle> raw = convection.raw_surface();
  for (const RawTriangle& t : raw) stats.thin_facets += t.thin;
  const std::size_t convection_surface_size = raw.size() - stats.thin_facets;
  if (options.mode == SurfaceMode::surface) {
    std::vector<Cell_handle> scratch;
    auto dropped = [&](const RawTriangle& t) {
      return t.thin || in_bubble(t.inside, convection, options.bubble_cells, scratch);
    };
    raw.erase(std::remove_if(raw.begin(), raw.end(), dropped), raw.end());
    stats.bubble_triangles = convection_surface_size - raw.size();
  }
  // Output vertices: those used by a kept triangle, in input order.
  std::vector<std::uint32_t> slot(points.size(), std::numeric_limits<std::uint32_t>::max());
  for (const RawTriangle& t : raw)
    for (Vertex_handle v : t.vertices) slot[v->info().id] = 0;
  for (std::uint32_t i = 0; i < slot.size(); ++i) {
    if (slot[i] != 0) continue;
    slot[i] = static_cast<std::uint32_t>(result.input_index.size());
    result.input_index.push_back(i);
    result.mesh.vertices.push_back(points[i]);
  }
  for (const RawTriangle& t : raw) {
    result.mesh.triangles.push_back(
        {slot[t.vertices[0]->info().id], slot[t.vertices[1]->info().id], slot[t.vertices[2]->info().id]});
  }
  if (options.mode == SurfaceMode::surface) {
    const SplitCounts split = split_non_manifold(result.mesh);
    for (std::uint32_t v : split.copies_of) result.input_index.push_back(result.input_index[v]);
    stats.split_vertices = split.added_vertices;
    stats.paired_edges = split.paired_edges;
    result.mesh.normals = vertex_normals(result.mesh);
  }
  stats.triangles = result.mesh.triangles.size();
  stats.extraction_seconds = seconds_since(t0);
  return result;
}

}  // namespace convect::core
