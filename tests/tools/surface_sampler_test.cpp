// The scan simulator: samples lie on their surface, are area-weighted, and repeat with the seed.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "surface_sampler.hpp"

namespace convect::test {
namespace {

TEST(SurfaceSampler, TorusSamplesSatisfyTheTorusEquation) {
  tools::SampleOptions o;
  o.points = 2000;
  for (const core::Vec3& p : tools::sample_shape("torus", o)) {
    const double q = std::sqrt(p.x * p.x + p.y * p.y) - 1.0;
    EXPECT_NEAR(q * q + p.z * p.z, 0.35 * 0.35, 1e-12);
  }
}

TEST(SurfaceSampler, TorusSamplingIsAreaWeighted) {
  // Area element r (R + r cos v) du dv: the outer part (cos v > 0, distance to the axis > R)
  // holds (pi R + 2 r) / (2 pi R) = 0.611 of the area for R = 1, r = 0.35.
  tools::SampleOptions o;
  o.points = 200000;
  std::size_t outer = 0;
  for (const core::Vec3& p : tools::sample_shape("torus", o)) outer += std::hypot(p.x, p.y) > 1.0;
  EXPECT_NEAR(double(outer) / double(o.points), (M_PI + 2 * 0.35) / (2 * M_PI), 0.005);
}

TEST(SurfaceSampler, SameSeedSameSampleOtherSeedOtherSample) {
  tools::SampleOptions o;
  o.points = 100;
  o.noise = 0.01;
  o.random_rotation = true;
  const auto a = tools::sample_shape("sphere", o), b = tools::sample_shape("sphere", o);
  o.seed = 2;
  const auto c = tools::sample_shape("sphere", o);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
}

TEST(SurfaceSampler, BatchSizesDoNotChangeTheSample) {
  tools::SampleOptions o;
  o.points = 3000;
  o.noise = 0.001;
  o.random_rotation = true;
  const auto whole = tools::sample_shape("torus", o);
  for (const std::size_t batch_size : {std::size_t{1}, std::size_t{7}, std::size_t{2999}}) {
    tools::SampleStream stream("torus", o);
    std::vector<core::Vec3> got, batch;
    while (stream.next(batch, batch_size) > 0) {
      EXPECT_LE(batch.size(), batch_size);
      got.insert(got.end(), batch.begin(), batch.end());
    }
    EXPECT_EQ(got, whole) << batch_size;
  }
}

TEST(SurfaceSampler, NoiseDeviationIsRelativeToTheBoxOfThePointsOnTheSurface) {
  // The noise moves each point off the noise-free sample of the same seed by a Gaussian offset
  // whose deviation per coordinate is `noise` times the diagonal of that sample's bounding box.
  tools::SampleOptions o;
  o.points = 30000;
  const auto clean = tools::sample_shape("terrain", o);
  core::Vec3 lo = clean[0], hi = clean[0];
  for (const core::Vec3& p : clean) {
    lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
    hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
  }
  o.noise = 0.002;
  const auto noisy = tools::sample_shape("terrain", o);
  ASSERT_EQ(noisy.size(), clean.size());
  double sum = 0, sum_squares = 0;
  for (std::size_t i = 0; i < clean.size(); ++i)
    for (const double d : {noisy[i].x - clean[i].x, noisy[i].y - clean[i].y, noisy[i].z - clean[i].z}) {
      sum += d;
      sum_squares += d * d;
    }
  const double n = 3.0 * static_cast<double>(clean.size());
  const double deviation = std::sqrt(sum_squares / n - (sum / n) * (sum / n));
  EXPECT_NEAR(deviation, 0.002 * core::norm(core::sub(hi, lo)), 0.02 * 0.002 * core::norm(core::sub(hi, lo)));
  EXPECT_NEAR(sum / n, 0, 0.05 * deviation);
}

TEST(SurfaceSampler, RotationKeepsDistancesToTheCenter) {
  tools::SampleOptions o;
  o.points = 500;
  o.random_rotation = true;
  for (const core::Vec3& p : tools::sample_shape("two-spheres", o)) {
    const double r = std::sqrt(p.x * p.x + p.y * p.y + p.z * p.z);
    EXPECT_TRUE(std::fabs(r - 1.0) < 1e-12 || std::fabs(r - 0.5) < 1e-12) << r;
  }
}

TEST(SurfaceSampler, MeshSamplesFollowTriangleAreas) {
  // Two triangles in the plane z = 0 with areas 0.5 and 1.5.
  core::Mesh m{{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {2, 0, 0}, {5, 0, 0}, {2, 1, 0}}, {}, {{0, 1, 2}, {3, 4, 5}}};
  tools::SampleOptions o;
  o.points = 40000;
  std::size_t first = 0;
  for (const core::Vec3& p : tools::sample_mesh(m, o)) {
    EXPECT_EQ(p.z, 0);
    const bool in_first = p.x >= 0 && p.y >= 0 && p.x + p.y <= 1 + 1e-12;
    const bool in_second = p.y >= 0 && p.x >= 2 && (p.x - 2) / 3 + p.y <= 1 + 1e-12;
    EXPECT_TRUE(in_first || in_second) << p.x << " " << p.y;
    first += in_first;
  }
  EXPECT_NEAR(double(first) / double(o.points), 0.25, 0.01);
}

TEST(SurfaceSampler, TerrainSamplesLieOnTheHeightField) {
  tools::SampleOptions o;
  o.points = 1000;
  for (const core::Vec3& p : tools::sample_shape("terrain", o)) {
    EXPECT_LE(std::fabs(p.x), 1.0);
    EXPECT_LE(std::fabs(p.y), 1.0);
    EXPECT_NEAR(p.z, 0.15 * std::sin(3 * p.x) * std::cos(2 * p.y), 1e-15);
  }
}

TEST(SurfaceSampler, UnknownShapeAndEmptyMeshAreErrors) {
  EXPECT_THROW(tools::sample_shape("klein-bottle", {}), std::invalid_argument);
  EXPECT_THROW(tools::sample_mesh(core::Mesh{}, {}), std::invalid_argument);
}

}  // namespace
}  // namespace convect::test
