#include "convect/core/nested_passes.hpp"

#include <limits>

#include "convect/core/delaunay_k_nearest.hpp"

namespace convect::core {

std::vector<std::pair<Point, VertexInfo>> nested_points(const Delaunay& dt, const Convection& convection, int k) {
  std::uint32_t max_id = 0;
  for (auto v = dt.finite_vertices_begin(); v != dt.finite_vertices_end(); ++v) max_id = std::max(max_id, v->info().id);
  std::vector<bool> reached(std::size_t(max_id) + 1, false);
  for (auto c = dt.all_cells_begin(); c != dt.all_cells_end(); ++c) {
    if (!convection.swept(c)) continue;
    for (int i = 0; i < 4; ++i)
      if (!dt.is_infinite(c->vertex(i))) reached[c->vertex(i)->info().id] = true;
  }
  std::vector<std::pair<Point, VertexInfo>> out;
  DelaunayKNearest nearest(dt);
  for (auto v = dt.finite_vertices_begin(); v != dt.finite_vertices_end(); ++v) {
    if (reached[v->info().id]) continue;
    int found = 0;
    nearest.kth_other_squared_distance(v, k, found);
    int unreached = 0;
    for (Vertex_handle w : nearest.nearest()) unreached += !reached[w->info().id];
    if (2 * unreached <= found) continue;
    VertexInfo info = v->info();
    info.squared_rho = std::numeric_limits<double>::quiet_NaN();
    out.emplace_back(v->point(), info);
  }
  return out;
}

}  // namespace convect::core
