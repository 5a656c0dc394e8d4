// estimate_noise against samples of a sphere with Gaussian noise of known deviation: the
// deviation across the surface and the spacing along it (the side of the area per sample).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "convect/core/delaunay_insertion.hpp"
#include "convect/core/delaunay_noise.hpp"
#include "test_points.hpp"

namespace convect::test {
namespace {

core::NoiseEstimate estimate_on_sphere(std::size_t n, double sigma) {
  std::vector<Vec3> points = random_on_sphere(n, 7);
  if (sigma > 0) {
    std::mt19937 random(11);
    std::normal_distribution<double> noise(0, sigma);
    for (Vec3& p : points) p = {p.x + noise(random), p.y + noise(random), p.z + noise(random)};
  }
  core::Delaunay dt;
  core::insert_points(dt, points, nullptr, 0, nullptr, {});
  return core::estimate_noise(dt);
}

TEST(NoiseEstimate, MeasuresTheNoiseAndTheSpacingOfASampledSphere) {
  const std::size_t n = 20000;
  const double spacing = std::sqrt(4 * M_PI / n);
  // The quadric through a neighbourhood follows the sphere's curvature: what is left is the noise.
  for (double sigma : {0.0, 0.1 * spacing, 0.3 * spacing}) {
    const core::NoiseEstimate e = estimate_on_sphere(n, sigma);
    EXPECT_EQ(e.samples, 1000u);
    EXPECT_NEAR(e.spacing, spacing, 0.1 * spacing) << sigma;
    EXPECT_NEAR(e.deviation, sigma, 0.15 * sigma + 0.01 * spacing) << sigma;
    EXPECT_FALSE(core::thick_noise(e)) << sigma;
  }
  EXPECT_TRUE(core::thick_noise(estimate_on_sphere(n, spacing)));
}

TEST(NoiseEstimate, NeedsMoreSamplesThanANeighbourhood) {
  const core::NoiseEstimate e = estimate_on_sphere(20, 0);
  EXPECT_EQ(e.samples, 0u);
  EXPECT_FALSE(core::thick_noise(e));
}

}  // namespace
}  // namespace convect::test
