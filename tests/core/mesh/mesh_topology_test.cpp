#include <gtest/gtest.h>

#include "convect/core/mesh_topology.hpp"

namespace convect::test {
namespace {

core::Mesh tetrahedron() {
  return {{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}}, {}, {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {0, 3, 2}}};
}

TEST(MeshTopology, ClosedTetrahedronHasSixManifoldEdges) {
  const auto e = core::count_edges(tetrahedron());
  EXPECT_EQ(e.manifold, 6u);
  EXPECT_EQ(e.boundary, 0u);
  EXPECT_EQ(e.non_manifold, 0u);
  EXPECT_EQ(core::count_components(tetrahedron()), 1u);
}

TEST(MeshTopology, SingleTriangleHasThreeBoundaryEdges) {
  const core::Mesh m{{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {}, {{0, 1, 2}}};
  EXPECT_EQ(core::count_edges(m).boundary, 3u);
}

TEST(MeshTopology, ThreeTrianglesOnOneEdgeMakeItNonManifold) {
  const core::Mesh m{{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0, -1, 0}}, {}, {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}}};
  const auto e = core::count_edges(m);
  EXPECT_EQ(e.non_manifold, 1u);
  EXPECT_EQ(e.boundary, 6u);
}

TEST(MeshTopology, ComponentsIgnoreUnusedVertices) {
  core::Mesh m = tetrahedron();
  m.vertices.push_back({5, 5, 5});  // unused
  for (int i = 0; i < 3; ++i) m.vertices.push_back({10.0 + i, 0, i == 2 ? 1.0 : 0.0});
  m.triangles.push_back({5, 6, 7});
  EXPECT_EQ(core::count_components(m), 2u);
}

}  // namespace
}  // namespace convect::test
