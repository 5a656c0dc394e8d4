// Nested components (paper 000, end of section 3.5): SHRINK repeated on the points a pass left
// unreached, checked against the definition (the inner surface is SHRINK of the inner points
// alone, reversed) and against the topology of the sampled surfaces.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "convect/core/delaunay_insertion.hpp"
#include "convect/core/mesh_quality.hpp"
#include "convect/core/nested_passes.hpp"
#include "convect/core/reconstruct.hpp"
#include "test_points.hpp"

namespace convect::test {
namespace {

using Key = std::array<std::array<double, 3>, 3>;

/// The triangles by coordinates, rotated so that the smallest vertex comes first.
std::set<Key> keys(const core::Mesh& mesh, bool reversed = false) {
  std::set<Key> out;
  for (const core::Triangle& t : mesh.triangles) {
    Key k;
    for (int i = 0; i < 3; ++i) {
      const Vec3& p = mesh.vertices[t[reversed && i > 0 ? 3 - i : i]];
      k[i] = {p.x, p.y, p.z};
    }
    std::rotate(k.begin(), std::min_element(k.begin(), k.end()), k.end());
    out.insert(k);
  }
  return out;
}

core::Reconstruction surface(const std::vector<Vec3>& points, bool nested) {
  core::ReconstructionOptions o;
  o.nested = nested;
  return core::reconstruct(points, o);
}

TEST(NestedPasses, TwoConcentricSpheresGiveTwoSurfaces) {
  const std::vector<Vec3> outer = random_on_sphere(3000, 1, 1.0), inner = random_on_sphere(800, 2, 0.5);
  std::vector<Vec3> points = outer;
  points.insert(points.end(), inner.begin(), inner.end());

  const core::Reconstruction one = surface(points, false);
  EXPECT_EQ(evaluate_mesh(one.mesh).components, 1u);
  EXPECT_EQ(one.stats.nested_passes, 0u);

  const core::Reconstruction two = surface(points, true);
  const core::MeshQuality q = evaluate_mesh(two.mesh);
  EXPECT_EQ(two.stats.nested_passes, 1u);
  EXPECT_EQ(q.components, 2u);
  EXPECT_EQ(q.euler_characteristic, 4);  // two spheres
  EXPECT_EQ(q.boundary_edges, 0u);
  EXPECT_EQ(q.non_manifold_edges, 0u);
  EXPECT_EQ(q.inconsistent_edges, 0u);
  // A shell: the inner surface faces the cavity, so the volume is the difference of the balls'
  // (sampled polyhedra a little inside the spheres).
  const double shell = 4.0 / 3.0 * M_PI * (1 - 0.125);
  EXPECT_NEAR(q.signed_volume, shell, 0.05 * shell);
  // By the definition: the first pass alone, plus the inner points' own surface reversed.
  std::set<Key> expected = keys(one.mesh);
  const std::set<Key> inner_surface = keys(surface(inner, false).mesh, true);
  expected.insert(inner_surface.begin(), inner_surface.end());
  EXPECT_TRUE(keys(two.mesh) == expected);
}

TEST(NestedPasses, StraySamplesBelowTheSurfaceStartNoPass) {
  // Samples a little below a sphere stay unreached; their nearest neighbours are reached.
  std::vector<Vec3> points = random_on_sphere(3000, 5, 1.0);
  const std::vector<Vec3> strays = random_on_sphere(40, 6, 0.97);
  points.insert(points.end(), strays.begin(), strays.end());
  core::Delaunay dt;
  core::insert_points(dt, points, nullptr, 0, nullptr, {});
  core::Convection convection(dt, {core::kDefaultPocketRatio, 4});
  convection.shrink();
  std::set<core::Vertex_handle> reached;
  for (auto c = dt.all_cells_begin(); c != dt.all_cells_end(); ++c)
    if (convection.swept(c))
      for (int i = 0; i < 4; ++i) reached.insert(c->vertex(i));
  const std::size_t unreached = dt.number_of_vertices() + 1 - reached.size();  // +1: the infinite vertex
  EXPECT_GT(unreached, 0u) << "the input should leave some strays unreached";
  EXPECT_TRUE(core::nested_points(dt, convection, 4).empty());
  const core::Reconstruction plain = surface(points, false), nested = surface(points, true);
  EXPECT_EQ(nested.stats.nested_passes, 0u);
  EXPECT_TRUE(keys(plain.mesh) == keys(nested.mesh));
}

}  // namespace
}  // namespace convect::test
