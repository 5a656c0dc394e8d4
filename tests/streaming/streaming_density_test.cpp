// rho over a triangulation that loses vertices (eviction with the density rule): the vertices
// that stay keep their distances to the leaving ones among their k nearest, so rho after the
// rebuild equals the k-th nearest distance over all the points, by brute force. And rho from the
// window of the last slices equals it too, with the walk taking the vertices below the window.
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
  streaming::StreamingDensity density(dt, k, future, streaming::Axis::x);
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

/// The squared distance from p to its k-th nearest other point of `points`, by brute force.
double brute_squared_rho(const std::vector<Vec3>& points, const core::Point& p, int k) {
  std::vector<double> d;
  for (const Vec3& q : points)
    if (q.x != p.x() || q.y != p.y() || q.z != p.z()) d.push_back(core::squared_distance({q.x, q.y, q.z}, {p.x(), p.y(), p.z()}));
  std::nth_element(d.begin(), d.begin() + (k - 1), d.end());
  return d[k - 1];
}

TEST(StreamingDensity, RhoFromTheWindowOfTheLastSlicesIsExact) {
  std::vector<Vec3> points = random_in_cube(2000, 9);
  std::sort(points.begin(), points.end(), [](const Vec3& a, const Vec3& b) { return a.x < b.x; });
  const int k = 4;
  core::Delaunay dt;
  streaming::FutureRegion future({{-1, -1, -1}, {1, 1, 1}}, streaming::Axis::x);
  streaming::StreamingDensity density(dt, k, future, streaming::Axis::x);
  // Eight slices along x, each followed by the rho searches a stream makes: those not final yet.
  const std::size_t slices = 8, per = points.size() / slices;
  std::size_t checked = 0;
  for (std::size_t s = 0; s < slices; ++s) {
    const std::vector<Vec3> slice(points.begin() + s * per, points.begin() + (s + 1) * per);
    std::vector<core::Vertex_handle> fresh;
    core::insert_points(dt, slice, nullptr, static_cast<std::uint32_t>(s * per), &fresh, {});
    const bool last = s + 1 == slices;
    const double bound = last ? 1 : points[(s + 1) * per].x;
    future.raise(bound);
    if (last) future.close();
    density.next_slice(fresh, bound);
    for (auto v = dt.finite_vertices_begin(); v != dt.finite_vertices_end(); ++v) {
      const std::optional<double> rho = density.squared_rho(v);
      if (!rho) continue;
      EXPECT_EQ(*rho, brute_squared_rho(points, v->point(), k)) << "vertex " << v->info().id;
      ++checked;
    }
  }
  EXPECT_GT(checked, points.size());  // every vertex once final, some asked again
  EXPECT_GT(density.window_answers(), 1000u);
  EXPECT_GT(density.walks(), 0u);
}

}  // namespace
}  // namespace convect::test
