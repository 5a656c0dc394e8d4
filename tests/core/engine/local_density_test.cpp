// rho(v) by the Delaunay-graph walk against an all-pairs scan.
#include <gtest/gtest.h>

#include <algorithm>

#include "convect/core/local_density.hpp"
#include "test_points.hpp"

namespace convect::test {
namespace {

void expect_exact_kth_neighbor(const std::vector<Vec3>& input, int k) {
  core::Delaunay dt;
  for (const Vec3& p : input) dt.insert(core::Point(p.x, p.y, p.z));
  core::KthNeighborSquaredDistance kth(k);
  std::vector<core::Vertex_handle> vs;
  for (auto v = dt.finite_vertices_begin(); v != dt.finite_vertices_end(); ++v) vs.push_back(v);
  for (core::Vertex_handle v : vs) {
    std::vector<double> d;
    for (core::Vertex_handle w : vs)
      if (w != v) d.push_back(CGAL::squared_distance(v->point(), w->point()));
    std::sort(d.begin(), d.end());
    ASSERT_EQ(kth(dt, v), d[std::min<std::size_t>(k, d.size()) - 1]);
  }
}

TEST(LocalDensity, KthNeighborIsExactOnRandomPoints) {
  for (int k : {1, 4, 9}) expect_exact_kth_neighbor(random_in_cube(500, 3), k);
}

TEST(LocalDensity, KthNeighborIsExactOnSurfaceSamples) {
  expect_exact_kth_neighbor(random_on_torus(800, 4), 4);
  expect_exact_kth_neighbor(random_patch(500, 2, 0.0), 6);
}

TEST(LocalDensity, KthNeighborIsExactOnGridWithTies) { expect_exact_kth_neighbor(grid(5), 4); }

TEST(LocalDensity, FewerPointsThanKGivesTheFarthest) {
  expect_exact_kth_neighbor({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 1}}, 10);
}

}  // namespace
}  // namespace convect::test
