// The evaluator's figures on meshes whose answers are known by construction.
#include <gtest/gtest.h>

#include <algorithm>

#include "convect/core/error.hpp"
#include "convect/core/mesh_quality.hpp"
#include "core/mesh/test_meshes.hpp"

namespace convect::core {
namespace {

TEST(MeshQuality, ClosedTetrahedron) {
  const MeshQuality q = evaluate_mesh(tetrahedron());
  EXPECT_EQ(q.vertices, 4u);
  EXPECT_EQ(q.edges, 6u);
  EXPECT_EQ(q.triangles, 4u);
  EXPECT_EQ(q.euler_characteristic, 2);
  EXPECT_EQ(q.boundary_edges + q.non_manifold_edges + q.non_manifold_vertices + q.inconsistent_edges, 0u);
  EXPECT_EQ(q.components, 1u);
  EXPECT_NEAR(q.signed_volume, 1.0 / 6, 1e-15);
}

TEST(MeshQuality, TrianglesNotInComparesPositionsUpToRotation) {
  const Mesh a = tetrahedron();
  Mesh b = a;
  // Renumbered vertices and rotated triangles are the same triangles.
  std::reverse(b.vertices.begin(), b.vertices.end());
  for (Triangle& t : b.triangles) t = {3 - t[1], 3 - t[2], 3 - t[0]};
  EXPECT_EQ(triangles_not_in(a, b), 0u);
  // A flipped triangle is a different one, both ways; a missing one counts on one side.
  std::swap(b.triangles[0][1], b.triangles[0][2]);
  b.triangles.pop_back();
  EXPECT_EQ(triangles_not_in(a, b), 2u);
  EXPECT_EQ(triangles_not_in(b, a), 1u);
  // Multiplicity counts.
  b = a;
  b.triangles.push_back(a.triangles[0]);
  EXPECT_EQ(triangles_not_in(b, a), 1u);
}

TEST(MeshQuality, FlippedTriangleMakesItsThreeEdgesInconsistent) {
  Mesh m = tetrahedron();
  std::swap(m.triangles[3][1], m.triangles[3][2]);
  const MeshQuality q = evaluate_mesh(m);
  EXPECT_EQ(q.inconsistent_edges, 3u);
  EXPECT_EQ(q.boundary_edges, 0u);
}

TEST(MeshQuality, InwardTetrahedronHasNegativeVolume) {
  Mesh m = tetrahedron();
  for (Triangle& t : m.triangles) std::swap(t[1], t[2]);
  EXPECT_NEAR(evaluate_mesh(m).signed_volume, -1.0 / 6, 1e-15);
  EXPECT_EQ(evaluate_mesh(m).inconsistent_edges, 0u);
}

TEST(MeshQuality, TorusHasEulerCharacteristicZero) {
  const MeshQuality q = evaluate_mesh(grid_torus(24, 12));
  EXPECT_EQ(q.euler_characteristic, 0);
  EXPECT_EQ(q.boundary_edges + q.non_manifold_edges + q.non_manifold_vertices + q.inconsistent_edges, 0u);
  EXPECT_GT(q.signed_volume, 0);
}

TEST(MeshQuality, OpenSquareHasFourBoundaryEdges) {
  const MeshQuality q = evaluate_mesh(square(0));
  EXPECT_EQ(q.boundary_edges, 4u);
  EXPECT_EQ(q.euler_characteristic, 1);
  EXPECT_EQ(q.non_manifold_vertices, 0u);
}

TEST(MeshQuality, TwoTetrahedraOnOneVertexMakeANonManifoldVertex) {
  // Two tetrahedra, the second's apex (vertex 7) replaced by the first's vertex 0: one vertex,
  // two fans.
  Mesh m = join(tetrahedron(), tetrahedron({-1, -1, -1}));
  for (Triangle& t : m.triangles)
    for (std::uint32_t& v : t)
      if (v == 7) v = 0;
  const MeshQuality q = evaluate_mesh(m);
  EXPECT_EQ(q.non_manifold_vertices, 1u);
  EXPECT_EQ(q.non_manifold_edges, 0u);
  EXPECT_EQ(q.components, 1u);
  EXPECT_EQ(q.vertices, 7u);
}

TEST(MeshQuality, ThreeTrianglesOnAnEdge) {
  Mesh m;
  m.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}};
  m.triangles = {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}};
  const MeshQuality q = evaluate_mesh(m);
  EXPECT_EQ(q.non_manifold_edges, 1u);
  EXPECT_EQ(q.boundary_edges, 6u);
}

TEST(MeshQuality, DegenerateAndDuplicateTriangles) {
  Mesh m = square(0);
  m.vertices.push_back({2, 0, 0});
  m.triangles.push_back({0, 1, 4});  // collinear: zero area
  m.triangles.push_back({0, 0, 1});  // a repeated vertex
  m.triangles.push_back({2, 0, 3});  // the second triangle again, rotated
  const MeshQuality q = evaluate_mesh(m);
  EXPECT_EQ(q.degenerate_triangles, 2u);
  EXPECT_EQ(q.duplicate_triangles, 1u);
}

TEST(SurfaceDistance, ParallelSquaresAreTheirSpacingApart) {
  const Mesh a = square(0), b = square(0.25);
  const std::vector<Vec3> samples = sample_surface(a, 2000, 7);
  EXPECT_EQ(samples.size(), 2004u);  // the 4 vertices and the random points
  for (const Vec3& p : samples) {
    EXPECT_EQ(p.z, 0);
    EXPECT_TRUE(p.x >= 0 && p.x <= 1 && p.y >= 0 && p.y <= 1);
  }
  const DistanceStats d = distances_to_mesh(samples, b);
  EXPECT_EQ(d.samples, samples.size());
  EXPECT_NEAR(d.mean, 0.25, 1e-12);
  EXPECT_NEAR(d.p95, 0.25, 1e-12);
  EXPECT_NEAR(d.max, 0.25, 1e-12);
}

TEST(SurfaceDistance, AMeshIsAtDistanceZeroFromItself) {
  const Mesh t = grid_torus(24, 12);
  const DistanceStats d = distances_to_mesh(sample_surface(t, 5000, 3), t);
  EXPECT_LT(d.max, 1e-12);
}

TEST(SurfaceDistance, SamplingIsAreaWeighted) {
  // A big square and a small one far apart: the small one, 1/100 of the area, gets about 1% of
  // the random points.
  Mesh small = square(0);
  for (Vec3& v : small.vertices) v = {v.x * 0.1 + 5, v.y * 0.1, 3};
  const Mesh m = join(square(0), small);
  const std::vector<Vec3> s = sample_surface(m, 100000, 11);
  std::size_t on_small = 0;
  for (std::size_t i = 8; i < s.size(); ++i) on_small += s[i].z == 3;
  EXPECT_NEAR(static_cast<double>(on_small) / 100000, 1.0 / 101, 0.002);
}

TEST(SurfaceDistance, ToPointsIsTheNearestPoint) {
  const std::vector<Vec3> targets = {{0, 0, 0}, {10, 0, 0}};
  const DistanceStats d = distances_to_points({{1, 0, 0}, {7, 0, 0}, {0, 3, 4}}, targets);
  EXPECT_DOUBLE_EQ(d.max, 5);
  EXPECT_DOUBLE_EQ(d.mean, (1 + 3 + 5) / 3.0);
  EXPECT_EQ(d.farthest.x, 0);  // where the max is: (0, 3, 4)
  EXPECT_EQ(d.farthest.y, 3);
  EXPECT_EQ(d.farthest.z, 4);
  EXPECT_THROW(distances_to_points({{0, 0, 0}}, {}), InvalidInput);
  EXPECT_THROW(distances_to_mesh({{0, 0, 0}}, Mesh{}), InvalidInput);
}

}  // namespace
}  // namespace convect::core
