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

/// The estimate on the points' own triangulation, as estimate_noise(points) defines it.
core::NoiseEstimate on_triangulation(const std::vector<Vec3>& points) {
  core::Delaunay dt;
  core::insert_points(dt, points, nullptr, 0, nullptr, {});
  return dt.dimension() == 3 ? core::estimate_noise(dt) : core::NoiseEstimate{};
}

TEST(NoiseEstimate, OfPointsIsThatOfTheirTriangulation) {
  // Noisy and clean, with copies of points (merged by the triangulation), on a grid whose
  // neighbours tie in distance, and too few or flat points (no estimate).
  std::vector<Vec3> noisy = random_on_sphere(20000, 3);
  std::mt19937 random(5);
  std::normal_distribution<double> noise(0, 0.004);
  for (Vec3& p : noisy) p = {p.x + noise(random), p.y + noise(random), p.z + noise(random)};
  std::vector<Vec3> copies = random_on_torus(5000, 9);
  copies.insert(copies.end(), copies.begin(), copies.begin() + 2000);
  std::vector<Vec3> flat;
  for (const Vec3& p : grid(40))
    if (p.z == 0) flat.push_back(p);
  const std::vector<std::vector<Vec3>> inputs{noisy, random_on_sphere(30, 4), copies, cube_surface_grid(24), flat,
                                              random_on_sphere(20, 1)};
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    const core::NoiseEstimate expected = on_triangulation(inputs[i]), e = core::estimate_noise(inputs[i]);
    EXPECT_EQ(e.samples, expected.samples) << i;
    EXPECT_EQ(e.deviation, expected.deviation) << i;
    EXPECT_EQ(e.spacing, expected.spacing) << i;
  }
  EXPECT_GT(on_triangulation(inputs[0]).samples, 0u);  // not only empty estimates compared
  EXPECT_EQ(on_triangulation(flat).samples, 0u);
  // Exactly cospherical points, many neighbours at one distance: the walk of the triangulation
  // and the k-d tree list those in another order, which moves the sums in their last bits.
  const std::vector<Vec3> tied = integer_sphere(200);
  const core::NoiseEstimate expected = on_triangulation(tied), e = core::estimate_noise(tied);
  EXPECT_EQ(e.samples, expected.samples);
  EXPECT_NEAR(e.deviation, expected.deviation, 1e-12 * expected.deviation);
  EXPECT_EQ(e.spacing, expected.spacing);
}

TEST(NoiseEstimate, NeedsMoreSamplesThanANeighbourhood) {
  const core::NoiseEstimate e = estimate_on_sphere(20, 0);
  EXPECT_EQ(e.samples, 0u);
  EXPECT_FALSE(core::thick_noise(e));
}

}  // namespace
}  // namespace convect::test
