// rho(v)^2 from the kd-tree against an all-pairs scan.
#include <gtest/gtest.h>

#include <algorithm>

#include "convect/core/local_density.hpp"
#include "test_points.hpp"

namespace convect::test {
namespace {

void expect_exact_kth_neighbor(const std::vector<Vec3>& input, int k) {
  std::vector<core::KNearest::Coords> pts;
  for (const Vec3& p : input) pts.push_back({p.x, p.y, p.z});
  const core::KNearest tree(pts);
  for (const auto& q : pts) {
    std::vector<double> d;
    for (const auto& w : pts)
      if (w != q) d.push_back((q[0] - w[0]) * (q[0] - w[0]) + (q[1] - w[1]) * (q[1] - w[1]) + (q[2] - w[2]) * (q[2] - w[2]));
    std::sort(d.begin(), d.end());
    ASSERT_EQ(tree.kth_other_squared_distance(q, k), d[std::min<std::size_t>(k, d.size()) - 1]);
  }
}

TEST(LocalDensity, KthNeighborIsExactOnRandomPoints) {
  for (int k : {1, 4, 9, 64}) expect_exact_kth_neighbor(random_in_cube(700, 3), k);
}

TEST(LocalDensity, KthNeighborIsExactOnSurfaceSamples) {
  expect_exact_kth_neighbor(random_on_torus(800, 4), 4);
  expect_exact_kth_neighbor(random_patch(500, 2, 0.0), 6);
}

TEST(LocalDensity, KthNeighborIsExactOnGridWithTies) { expect_exact_kth_neighbor(grid(6), 4); }

TEST(LocalDensity, FewerPointsThanKGivesTheFarthest) {
  expect_exact_kth_neighbor({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 1}}, 10);
}

}  // namespace
}  // namespace convect::test
