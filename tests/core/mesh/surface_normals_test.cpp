// Vertex normals from the surface: known directions, and the same bits whatever the order the
// triangles of a fan are given in.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "convect/core/surface_normals.hpp"
#include "core/mesh/test_meshes.hpp"

namespace convect::core {
namespace {

TEST(SurfaceNormals, TetrahedronCornerPointsOutward) {
  const std::vector<Vec3> n = vertex_normals(tetrahedron());
  const double s = 1 / std::sqrt(3.0);
  EXPECT_NEAR(n[0].x, -s, 1e-15);
  EXPECT_NEAR(n[0].y, -s, 1e-15);
  EXPECT_NEAR(n[0].z, -s, 1e-15);
  // Vertex 1, (1, 0, 0): faces with normals -z, -y and (1, 1, 1): the sum (0.5, 0, 0) after
  // area weighting.
  EXPECT_NEAR(n[1].x, 1, 1e-15);
  EXPECT_NEAR(n[1].y, 0, 1e-15);
  EXPECT_NEAR(n[1].z, 0, 1e-15);
}

TEST(SurfaceNormals, TorusNormalsPointAwayFromTheCoreCircle) {
  const Mesh t = grid_torus(32, 16);
  const std::vector<Vec3> n = vertex_normals(t);
  for (std::size_t v = 0; v < t.vertices.size(); ++v) {
    const Vec3& p = t.vertices[v];
    const double r = std::hypot(p.x, p.y);
    const Vec3 core{p.x / r, p.y / r, 0};  // the nearest point of the circle of radius 1
    const Vec3 out{p.x - core.x, p.y - core.y, p.z};
    EXPECT_GT(out.x * n[v].x + out.y * n[v].y + out.z * n[v].z, 0.25) << v;
    EXPECT_NEAR(std::sqrt(n[v].x * n[v].x + n[v].y * n[v].y + n[v].z * n[v].z), 1, 1e-12);
  }
}

TEST(SurfaceNormals, FanNormalDoesNotDependOnTheOrderOfItsTriangles) {
  const Mesh t = grid_torus(20, 10);
  std::vector<std::array<Vec3, 3>> fan;
  for (const Triangle& tri : t.triangles)
    if (tri[0] == 5 || tri[1] == 5 || tri[2] == 5) fan.push_back({t.vertices[tri[0]], t.vertices[tri[1]], t.vertices[tri[2]]});
  ASSERT_EQ(fan.size(), 6u);
  std::vector<std::array<Vec3, 3>> copy = fan;
  const Vec3 expected = fan_normal(copy);
  std::mt19937 rng(3);
  for (int round = 0; round < 20; ++round) {
    std::shuffle(fan.begin(), fan.end(), rng);
    for (auto& tri : fan) std::rotate(tri.begin(), tri.begin() + rng() % 3, tri.end());  // same orientation
    copy = fan;
    const Vec3 n = fan_normal(copy);
    EXPECT_EQ(n.x, expected.x);
    EXPECT_EQ(n.y, expected.y);
    EXPECT_EQ(n.z, expected.z);
  }
}

TEST(SurfaceNormals, CancellingFanAndUnusedVertexGiveZero) {
  std::vector<std::array<Vec3, 3>> fan = {{Vec3{0, 0, 0}, Vec3{1, 0, 0}, Vec3{0, 1, 0}},
                                          {Vec3{0, 0, 0}, Vec3{0, 1, 0}, Vec3{1, 0, 0}}};
  const Vec3 n = fan_normal(fan);
  EXPECT_EQ(n.x * n.x + n.y * n.y + n.z * n.z, 0);
  Mesh m = square(0);
  m.vertices.push_back({5, 5, 5});
  const std::vector<Vec3> normals = vertex_normals(m);
  EXPECT_EQ(normals.back().x * normals.back().x + normals.back().y * normals.back().y + normals.back().z * normals.back().z, 0);
  EXPECT_EQ(normals[0].z, 1);
}

TEST(SurfaceNormals, UpdateComputesTheChangedFansAloneAndAsFromScratch) {
  Mesh m = tetrahedron();
  std::vector<Vec3> normals = vertex_normals(m);
  // Vertex 0 gets a copy (4) that takes one of its triangles: the fans of 0 and 4 change.
  const std::uint32_t copy = static_cast<std::uint32_t>(m.vertices.size());
  m.vertices.push_back(m.vertices[0]);
  for (Triangle& t : m.triangles) {
    auto corner = std::find(t.begin(), t.end(), 0u);
    if (corner == t.end()) continue;
    *corner = copy;
    break;
  }
  const Vec3 untouched{7, 7, 7};
  normals[1] = untouched;  // an unchanged fan is not computed again
  update_vertex_normals(m, {0, copy}, normals);
  const std::vector<Vec3> scratch = vertex_normals(m);
  ASSERT_EQ(normals.size(), m.vertices.size());
  for (std::uint32_t v : {0u, 2u, 3u, copy}) {
    EXPECT_EQ(normals[v].x, scratch[v].x) << v;
    EXPECT_EQ(normals[v].y, scratch[v].y) << v;
    EXPECT_EQ(normals[v].z, scratch[v].z) << v;
  }
  EXPECT_EQ(normals[1].x, untouched.x);
  // The copy's fan is one triangle, vertex 0's the other two: their normals differ.
  EXPECT_NE(normals[0].x * normals[copy].x + normals[0].y * normals[copy].y + normals[0].z * normals[copy].z, 1.0);
}

}  // namespace
}  // namespace convect::core
