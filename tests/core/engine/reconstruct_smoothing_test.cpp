// The smoothing in a reconstruction (reconstruct.hpp smoothing_neighbours): on a sphere sampled
// with noise thicker than the sampling, the same triangles, closer to the sphere, none turned over.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "convect/core/mesh_quality.hpp"
#include "convect/core/reconstruct.hpp"
#include "convect/core/surface_normals.hpp"
#include "convect/core/surface_smoothing.hpp"
#include "test_points.hpp"

namespace convect::test {
namespace {

/// Mean distance of the mesh's vertices to the unit sphere.
double mean_off_sphere(const core::Mesh& m) {
  double sum = 0;
  for (const Vec3& v : m.vertices) sum += std::abs(core::norm(v) - 1);
  return sum / static_cast<double>(m.vertices.size());
}

TEST(ReconstructSmoothing, ANoisySphereComesCloserWithTheSameTriangles) {
  // 3,000 samples (spacing about 0.065) moved radially by a deviation of 0.035.
  std::vector<Vec3> points = random_on_sphere(3000, 7);
  std::mt19937 random(8);
  std::normal_distribution<double> noise(0, 0.035);
  for (Vec3& p : points) p = core::scale(p, 1 + noise(random));
  core::ReconstructionOptions plain;
  core::ReconstructionOptions smoothed = plain;
  smoothed.smoothing_neighbours = core::kDefaultSmoothingNeighbours;
  smoothed.smoothing_radius = 0.3;  // about 5 spacings
  const core::Reconstruction a = core::reconstruct(points, plain);
  const core::Reconstruction b = core::reconstruct(points, smoothed);

  ASSERT_EQ(a.mesh.triangles, b.mesh.triangles);
  ASSERT_EQ(a.input_index, b.input_index);
  EXPECT_EQ(a.stats.smoothed_vertices, 0u);
  EXPECT_GT(b.stats.smoothed_vertices, a.mesh.vertices.size() / 2);
  EXPECT_EQ(b.stats.smoothed_vertices + b.stats.smoothing_held, a.mesh.vertices.size() - a.stats.split_vertices);
  for (std::size_t v = 0; v < b.mesh.vertices.size(); ++v)  // copies of one sample stay together
    EXPECT_EQ(b.mesh.vertices[v], b.mesh.vertices[std::find(b.input_index.begin(), b.input_index.end(), b.input_index[v]) -
                                                  b.input_index.begin()]);
  EXPECT_LT(mean_off_sphere(b.mesh), 0.6 * mean_off_sphere(a.mesh));
  for (const core::Triangle& t : a.mesh.triangles) {
    auto area = [&](const core::Mesh& m) {
      return core::cross(core::sub(m.vertices[t[1]], m.vertices[t[0]]), core::sub(m.vertices[t[2]], m.vertices[t[0]]));
    };
    EXPECT_GT(core::dot(area(a.mesh), area(b.mesh)), 0);
  }
  // Normals are the moved surface's.
  EXPECT_EQ(b.mesh.normals, core::vertex_normals(b.mesh));
  EXPECT_NE(b.mesh.normals, a.mesh.normals);
}

}  // namespace
}  // namespace convect::test
