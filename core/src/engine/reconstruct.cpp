#include "convect/core/reconstruct.hpp"

#include <CGAL/spatial_sort.h>

#include <chrono>
#include <cmath>
#include <numeric>
#include <string>

#include "convect/core/convection.hpp"
#include "convect/core/error.hpp"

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

/// Spatial-sort traits over indices into the input, so that sorting moves 4-byte indices.
struct IndexSortTraits {
  const std::vector<Vec3>* pts;
  using Point_3 = std::uint32_t;
  template <int Axis>
  struct Less {
    const std::vector<Vec3>* p;
    double at(std::uint32_t i) const { return Axis == 0 ? (*p)[i].x : Axis == 1 ? (*p)[i].y : (*p)[i].z; }
    bool operator()(std::uint32_t a, std::uint32_t b) const { return at(a) < at(b); }
  };
  using Less_x_3 = Less<0>;
  using Less_y_3 = Less<1>;
  using Less_z_3 = Less<2>;
  Less_x_3 less_x_3_object() const { return {pts}; }
  Less_y_3 less_y_3_object() const { return {pts}; }
  Less_z_3 less_z_3_object() const { return {pts}; }
};

/// Inserts the points in spatial (Hilbert) order, reporting progress; returns duplicates merged.
std::uint64_t build_delaunay(Delaunay& dt, const std::vector<Vec3>& points, const ProgressCallback& progress) {
  std::vector<std::uint32_t> order(points.size());
  std::iota(order.begin(), order.end(), 0u);
  CGAL::spatial_sort(order.begin(), order.end(), IndexSortTraits{&points});
  std::uint64_t duplicates = 0;
  Cell_handle hint;
  constexpr std::size_t kReportEvery = 1u << 16;
  for (std::size_t n = 0; n < order.size(); ++n) {
    const Vec3& p = points[order[n]];
    const std::size_t before = dt.number_of_vertices();
    Vertex_handle v = dt.insert(Point(p.x, p.y, p.z), hint);
    if (dt.number_of_vertices() == before) {
      ++duplicates;
      // Keep the first occurrence in input order as the vertex's id.
      if (order[n] < v->info().id) v->info().id = order[n];
    } else {
      v->info().id = order[n];
    }
    hint = v->cell();
    if (progress && (n + 1) % kReportEvery == 0) progress({"delaunay", n + 1, order.size()});
  }
  if (progress) progress({"delaunay", order.size(), order.size()});
  return duplicates;
}

}  // namespace

Reconstruction reconstruct(const std::vector<Vec3>& points, const ReconstructionOptions& options) {
  check_points(points);
  Reconstruction result;
  ReconstructionStats& stats = result.stats;
  stats.input_points = points.size();

  auto t0 = Clock::now();
  Delaunay dt;
  stats.duplicates_merged = build_delaunay(dt, points, options.progress);
  stats.vertices = dt.number_of_vertices();
  if (dt.dimension() < 3)
    throw InvalidInput("fewer than 4 affinely independent points: the " + std::to_string(stats.vertices) +
                       " distinct input points span only dimension " + std::to_string(std::max(dt.dimension(), 0)));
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
  // Output vertices: those used by a kept triangle, in input order.
  std::vector<std::uint32_t> slot(points.size(), std::numeric_limits<std::uint32_t>::max());
  for (const RawTriangle& t : raw) {
    stats.thin_facets += t.thin;
    if (t.thin && options.mode != SurfaceMode::raw) continue;
    for (Vertex_handle v : t.vertices) slot[v->info().id] = 0;
  }
  for (std::uint32_t i = 0; i < slot.size(); ++i) {
    if (slot[i] != 0) continue;
    slot[i] = static_cast<std::uint32_t>(result.input_index.size());
    result.input_index.push_back(i);
    result.mesh.vertices.push_back(points[i]);
  }
  for (const RawTriangle& t : raw) {
    if (t.thin && options.mode != SurfaceMode::raw) continue;
    result.mesh.triangles.push_back(
        {slot[t.vertices[0]->info().id], slot[t.vertices[1]->info().id], slot[t.vertices[2]->info().id]});
  }
  stats.triangles = result.mesh.triangles.size();
  stats.extraction_seconds = seconds_since(t0);
  return result;
}

}  // namespace convect::core
