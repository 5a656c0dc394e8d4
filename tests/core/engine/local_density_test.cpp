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

/// The k nearest points to each point by an all-pairs sort on (distance, coordinates).
void expect_exact_nearest(const std::vector<Vec3>& input, int k) {
  std::vector<core::KNearest::Coords> pts;
  for (const Vec3& p : input) pts.push_back({p.x, p.y, p.z});
  const core::KNearest tree(pts);
  for (const auto& q : pts) {
    std::vector<std::pair<double, core::KNearest::Coords>> all;
    for (const auto& w : pts) all.emplace_back(core::squared_distance(q, w), w);
    std::sort(all.begin(), all.end());
    std::vector<core::KNearest::Coords> expected;
    for (std::size_t n = 0; n < std::min<std::size_t>(k, all.size()); ++n) expected.push_back(all[n].second);
    ASSERT_EQ(tree.nearest(q, k), expected);
  }
}

TEST(LocalDensity, NearestPointsAreExactAndTiesGoToTheSmallerCoordinates) {
  expect_exact_nearest(random_in_cube(500, 5), 24);
  expect_exact_nearest(grid(6), 24);  // ties at every distance
  expect_exact_nearest(grid(3), 64);  // fewer points than k: all of them
  EXPECT_TRUE(core::KNearest({{0, 0, 0}}).nearest({1, 1, 1}, 0).empty());
}

TEST(LocalDensity, RhoOfPointsCountsCopiesOnce) {
  // Points with copies (in scattered positions): each gets the k-th distance to the other
  // distinct points, by an all-pairs scan.
  std::vector<Vec3> points = random_in_cube(300, 8);
  for (std::size_t i = 0; i < 60; ++i) points.push_back(points[(i * 37) % 300]);
  std::swap(points[5], points[320]);
  const int k = 5;
  const std::vector<double> rho = core::squared_rho_of_points(points, k);
  ASSERT_EQ(rho.size(), points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const core::KNearest::Coords q{points[i].x, points[i].y, points[i].z};
    std::vector<core::KNearest::Coords> others;
    for (const Vec3& p : points) {
      const core::KNearest::Coords w{p.x, p.y, p.z};
      if (w != q && std::find(others.begin(), others.end(), w) == others.end()) others.push_back(w);
    }
    std::vector<double> d;
    for (const auto& w : others) d.push_back(core::squared_distance(q, w));
    std::sort(d.begin(), d.end());
    ASSERT_EQ(rho[i], d[k - 1]) << "point " << i;
  }
}

}  // namespace
}  // namespace convect::test
