// rho over a triangulation that loses vertices (eviction with the density rule): the vertices
// that stay keep their distances to the leaving ones among their k nearest, so rho after the
// rebuild equals the k-th nearest distance over all the points, by brute force.
#include <gtest/gtest.h>

#include <algorithm>

#include "../core/engine/test_points.hpp"
#include "convect/core/delaunay_insertion.hpp"
#include "convect/core/local_density.hpp"
#include "streaming_density.hpp"

namespace convect::test {
namespace {

TEST(StreamingDensity, RhoStaysExactWhenNeighboursAreEvicted) {
  const std::vector<Vec3> points = random_in_cube(600, 4);
  const int k = 4;
  core::Delaunay dt;
  core::insert_points(dt, points, nullptr, 0, nullptr, {});
  streaming::FutureRegion future({{-1, -1, -1}, {1, 1, 1}}, streaming::Axis::x);
  future.close();  // no later point: every rho is final
  streaming::StreamingDensity density(dt, k, future);
  auto leaving = [](core::Vertex_handle v) { return v->point().x() < 0; };  // half the points leave
  density.keep_leaving_neighbours(leaving);
  EXPECT_GT(density.kept_distances(), 0u);
  std::vector<std::pair<core::Point, core::VertexInfo>> kept;
  for (auto v = dt.finite_vertices_begin(); v != dt.finite_vertices_end(); ++v)
    if (!leaving(v)) kept.emplace_back(v->point(), v->info());
  core::Delaunay next;
  next.insert(kept.begin(), kept.end());
  dt.swap(next);
  std::size_t checked = 0;
  for (auto v = dt.finite_vertices_begin(); v != dt.finite_vertices_end(); ++v) {
    std::vector<double> d;
    for (const Vec3& p : points)
      if (p.x != v->point().x() || p.y != v->point().y() || p.z != v->point().z())
        d.push_back(core::squared_distance({p.x, p.y, p.z}, {v->point().x(), v->point().y(), v->point().z()}));
    std::nth_element(d.begin(), d.begin() + (k - 1), d.end());
    const std::optional<double> rho = density.squared_rho(v);
    ASSERT_TRUE(rho.has_value());
    EXPECT_EQ(*rho, d[k - 1]) << "vertex " << v->info().id;
    ++checked;
  }
  EXPECT_GT(checked, 200u);
}

}  // namespace
}  // namespace convect::test
