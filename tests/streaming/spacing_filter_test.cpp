// --min-spacing: checked against its definition by brute force.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "spacing_filter.hpp"

namespace convect::streaming {
namespace {

double distance(const core::Vec3& a, const core::Vec3& b) { return core::norm(core::sub(a, b)); }

TEST(SpacingFilter, KeepsExactlyThePointsFarFromEveryEarlierKeptOne) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<core::Vec3> points(3000);
  for (core::Vec3& p : points) p = {4 * u(rng), u(rng), u(rng)};
  std::sort(points.begin(), points.end(), [](const core::Vec3& a, const core::Vec3& b) { return a.x < b.x; });
  const double spacing = 0.15;
  SpacingFilter filter(spacing, Axis::x);
  std::vector<core::Vec3> kept;
  std::size_t most_held = 0;
  for (const core::Vec3& p : points) {
    const bool near = std::any_of(kept.begin(), kept.end(), [&](const core::Vec3& q) { return distance(p, q) < spacing; });
    ASSERT_EQ(filter.keep(p), !near);
    if (!near) kept.push_back(p);
    most_held = std::max(most_held, filter.held());
  }
  EXPECT_GT(kept.size(), 100u);
  EXPECT_LT(kept.size(), points.size() / 2);
  // Memory follows the band of width `spacing`: a small share of what was kept along 4 units.
  EXPECT_LT(most_held, kept.size() / 10);
}

}  // namespace
}  // namespace convect::streaming
