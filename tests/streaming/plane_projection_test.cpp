// The denoising stage of the slice source (plane_projection.hpp): each sample lands on the plane
// of its nearest samples as a brute-force search finds them, whatever the order of pushes and
// pops; the samples leave in sweep order; a noisy plane comes out thinner; a sample between two
// sides of a thin part stays.
#include <gtest/gtest.h>

#include <cstdint>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>

#include "convect/core/error.hpp"
#include "convect/core/surface_smoothing.hpp"
#include "plane_projection.hpp"

namespace convect::streaming {
namespace {

using core::Vec3;

/// `n` samples of the wavy sheet z = 0.1 sin(3x) cos(2y) over [0, 1]^2 with Gaussian noise of
/// deviation `noise` along z, sorted along x.
std::vector<Vec3> noisy_sheet(std::size_t n, double noise, std::uint64_t seed) {
  std::mt19937_64 random(seed);
  std::uniform_real_distribution<double> unit(0, 1);
  std::normal_distribution<double> offset(0, noise);
  std::vector<Vec3> points;
  for (std::size_t i = 0; i < n; ++i) {
    const double x = unit(random), y = unit(random);
    points.push_back({x, y, 0.1 * std::sin(3 * x) * std::cos(2 * y) + offset(random)});
  }
  std::sort(points.begin(), points.end(), [](const Vec3& a, const Vec3& b) { return a.x < b.x; });
  return points;
}

/// By definition: the plane of the k samples nearest to p (ordered by distance, then
/// coordinates) within the radius, found by looking at every sample.
Vec3 brute_force(const std::vector<Vec3>& all, const Vec3& p, int k, double radius) {
  std::vector<std::pair<double, std::array<double, 3>>> by_distance;
  for (const Vec3& q : all) {
    const double d = (q.x - p.x) * (q.x - p.x) + (q.y - p.y) * (q.y - p.y) + (q.z - p.z) * (q.z - p.z);
    if (d <= radius * radius) by_distance.push_back({d, {q.x, q.y, q.z}});
  }
  std::sort(by_distance.begin(), by_distance.end());
  std::vector<Vec3> nearest;
  for (std::size_t i = 0; i < by_distance.size() && i < static_cast<std::size_t>(k); ++i)
    nearest.push_back({by_distance[i].second[0], by_distance[i].second[1], by_distance[i].second[2]});
  return core::plane_fit_projection(p, nearest);
}

/// Pushes `points` (ids = their indices), popping after every `pop_every` pushes, on `threads`
/// threads until push `switch_at` and on the other count after it; every sample given out, in
/// order.
std::vector<std::pair<Vec3, std::uint32_t>> run(const std::vector<Vec3>& points, int k, double radius,
                                                std::size_t pop_every, double max_spread = INFINITY, int threads = 2,
                                                std::size_t switch_at = SIZE_MAX) {
  PlaneProjection projection(k, radius, max_spread, Axis::x, threads);
  std::vector<std::pair<Vec3, std::uint32_t>> out;
  auto drain = [&] {
    Vec3 p;
    std::uint32_t id = 0;
    while (projection.pop(p, id)) out.emplace_back(p, id);
  };
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (i == switch_at) projection.set_threads(3 - threads);
    projection.push(points[i], static_cast<std::uint32_t>(i));
    if ((i + 1) % pop_every == 0) drain();
  }
  projection.finish();
  drain();
  return out;
}

TEST(PlaneProjection, EachSampleGoesToThePlaneOfItsNearestSamples) {
  // 150,000 samples: more than two rounds of projection, so that windows are cut and forgotten.
  const std::vector<Vec3> points = noisy_sheet(150000, 0.002, 3);
  const int k = 24;
  const double radius = 0.02;
  const auto out = run(points, k, radius, 1000);
  ASSERT_EQ(out.size(), points.size());
  std::vector<bool> seen(points.size(), false);
  for (std::size_t i = 0; i < out.size(); ++i) {
    ASSERT_FALSE(seen[out[i].second]);
    seen[out[i].second] = true;
    if (i > 0) {
      ASSERT_LE(out[i - 1].first.x, out[i].first.x) << i;  // in sweep order
    }
  }
  // Against the definition on a spread of samples (the brute force looks at all of them).
  std::mt19937_64 random(7);
  for (int n = 0; n < 300; ++n) {
    const auto& [p, id] = out[random() % out.size()];
    EXPECT_EQ(p, brute_force(points, points[id], k, radius)) << id;
  }
  // Another interleaving of pushes and pops gives the same samples in the same order.
  EXPECT_EQ(run(points, k, radius, 1), out);
  EXPECT_EQ(run(points, k, radius, points.size()), out);
  // So does one thread, and two for the first rounds only (the slice source's first slice).
  EXPECT_EQ(run(points, k, radius, 1000, INFINITY, 1), out);
  EXPECT_EQ(run(points, k, radius, 1000, INFINITY, 2, 60000), out);
}

TEST(PlaneProjection, ANoisyPlaneComesOutThinner) {
  std::mt19937_64 random(5);
  std::uniform_real_distribution<double> unit(0, 1);
  std::normal_distribution<double> offset(0, 0.003);
  std::vector<Vec3> points, flat;
  for (int i = 0; i < 20000; ++i) {
    const double x = unit(random), y = unit(random);
    points.push_back({x, y, offset(random)});
    flat.push_back({x, y, 0});
  }
  std::sort(points.begin(), points.end(), [](const Vec3& a, const Vec3& b) { return a.x < b.x; });
  std::sort(flat.begin(), flat.end(), [](const Vec3& a, const Vec3& b) { return a.x < b.x; });
  auto rms_height = [](const std::vector<std::pair<Vec3, std::uint32_t>>& out) {
    double sum = 0;
    for (const auto& s : out) sum += s.first.z * s.first.z;
    return std::sqrt(sum / static_cast<double>(out.size()));
  };
  // 24 neighbours lie within about 0.02 at this density.
  EXPECT_LT(rms_height(run(points, 24, 0.04, 500)), 0.003 / 3);
  // Samples of a plane stay on it, where they are.
  for (const auto& [p, id] : run(flat, 24, 0.04, 500)) {
    EXPECT_NEAR(p.z, 0, 1e-15);
    EXPECT_NEAR(p.x, flat[id].x, 1e-15);
    EXPECT_NEAR(p.y, flat[id].y, 1e-15);
  }
}

TEST(PlaneProjection, ASampleWhoseNeighboursLieOnTwoSidesStays) {
  // Two parallel planes 0.01 apart, both within every neighbourhood: the plane of the nearest
  // samples lies between them, their spread about it 0.005 when the two sides count alike and at
  // least 0.002 unless one side has under 5% of them. With 0.002 allowed the samples stay;
  // with any spread allowed both sides move in toward the middle.
  std::mt19937_64 random(9);
  std::uniform_real_distribution<double> unit(0, 1);
  std::vector<Vec3> slab;
  for (int i = 0; i < 20000; ++i) slab.push_back({unit(random), unit(random), i % 2 ? 0.005 : -0.005});
  std::sort(slab.begin(), slab.end(), [](const Vec3& a, const Vec3& b) { return a.x < b.x; });
  std::size_t kept = 0, moved_in = 0;
  for (const auto& [p, id] : run(slab, 24, 0.04, 500, 0.002)) kept += p == slab[id];
  for (const auto& [p, id] : run(slab, 24, 0.04, 500)) moved_in += std::abs(p.z) < 0.004;
  EXPECT_GT(kept, slab.size() * 99 / 100);
  EXPECT_GT(moved_in, slab.size() * 9 / 10);
}

TEST(PlaneProjection, BadParametersAreRefused) {
  EXPECT_THROW(PlaneProjection(2, 0.1, 1, Axis::x, 2), core::InvalidInput);
  EXPECT_THROW(PlaneProjection(65, 0.1, 1, Axis::x, 2), core::InvalidInput);
  EXPECT_THROW(PlaneProjection(24, 0, 1, Axis::x, 2), core::InvalidInput);
  EXPECT_THROW(PlaneProjection(24, NAN, 1, Axis::x, 2), core::InvalidInput);
  EXPECT_THROW(PlaneProjection(24, 0.1, -1, Axis::x, 2), core::InvalidInput);
  EXPECT_THROW(PlaneProjection(24, 0.1, 1, Axis::x, 0), core::InvalidInput);
  EXPECT_THROW(PlaneProjection(24, 0.1, 1, Axis::x, 3), core::InvalidInput);
  PlaneProjection projection(24, 0.1, 1, Axis::x, 1);
  EXPECT_THROW(projection.set_threads(0), core::InvalidInput);
  EXPECT_THROW(projection.set_threads(3), core::InvalidInput);
}

}  // namespace
}  // namespace convect::streaming
