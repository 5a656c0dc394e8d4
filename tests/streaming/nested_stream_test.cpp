// Nested components streamed (paper 000, end of section 3.5): each pass hands the points it leaves
// unreached to a stream of its own. Checked against the in-core passes triangle for triangle in
// the exact regime, for every slicing and with eviction on and off, and against the topology of
// the sampled surfaces in the bounded regime.
#include "convect/core/delaunay_insertion.hpp"
#include "convect/core/nested_passes.hpp"
#include "stream_test_support.hpp"

namespace convect::test {
namespace {

/// Spheres about the origin, `counts[i]` points on the one of radius `radii[i]`, in sweep order.
std::vector<Vec3> nested_spheres(const std::vector<std::size_t>& counts, const std::vector<double>& radii, Axis axis) {
  std::vector<Vec3> points;
  for (std::size_t i = 0; i < counts.size(); ++i) {
    const std::vector<Vec3> s = random_on_sphere(counts[i], 40 + unsigned(i), radii[i]);
    points.insert(points.end(), s.begin(), s.end());
  }
  return sorted_along(points, axis);
}

core::ReconstructionOptions nested_in_core() {
  core::ReconstructionOptions o;
  o.nested = true;
  return o;
}

streaming::StreamOptions nested_stream(const std::vector<Vec3>& points, Axis axis, bool evict, unsigned max_lag) {
  streaming::StreamOptions o;
  o.bounds = bounding_box(points);
  o.axis = axis;
  o.evict = evict;
  o.max_lag = max_lag;
  o.nested_passes = core::kMaxNestedPasses;
  return o;
}

/// How many points the in-core first pass hands on (core::nested_points, the definition).
std::size_t handed_on_in_core(const std::vector<Vec3>& points) {
  core::Delaunay dt;
  core::insert_points(dt, points, nullptr, 0, nullptr, {});
  core::Convection convection(dt, {core::kDefaultPocketRatio, 4});
  convection.shrink();
  return core::nested_points(dt, convection, 4).size();
}

void expect_exact(const std::vector<Vec3>& points, Axis axis, std::uint64_t passes) {
  const std::multiset<Triangle> expected = in_core(points, nested_in_core());
  const std::size_t handed_on = handed_on_in_core(points);
  ASSERT_GT(handed_on, 0u);
  const std::vector<std::vector<std::size_t>> slicings = {
      {points.size()}, equal_slices(points.size(), 10), random_slices(points.size(), 3), random_slices(points.size(), 4)};
  for (bool evict : {false, true}) {
    for (const auto& sizes : slicings) {
      SCOPED_TRACE(std::to_string(sizes.size()) + " slices, evict " + std::to_string(evict));
      const PatchChecker got = stream(points, sizes, nested_stream(points, axis, evict, 0));
      EXPECT_EQ(got.triangles.size(), expected.size());
      EXPECT_TRUE(got.triangles == expected) << differing(got.triangles, expected) << " triangles differ";
      EXPECT_EQ(got.stats.nested_passes, passes);
      EXPECT_GE(got.stats.nested_points, handed_on);  // the later passes hand on some too
    }
  }
}

TEST(NestedStream, TwoConcentricSpheresEqualInCoreForEverySlicing) {
  expect_exact(nested_spheres({3000, 800}, {1.0, 0.5}, Axis::z), Axis::z, 1);
}

TEST(NestedStream, ThreeSpheresAlternateInAndOutAsInCore) {
  // The second nested pass's surface faces outward again: reversed twice on its way out.
  const std::vector<Vec3> points = nested_spheres({3000, 1100, 300}, {1.0, 0.6, 0.3}, Axis::x);
  expect_exact(points, Axis::x, 2);
  const PatchChecker got = stream(points, equal_slices(points.size(), 8), nested_stream(points, Axis::x, true, 0));
  const core::MeshQuality q = core::evaluate_mesh(mesh_of(got.triangles));
  EXPECT_EQ(q.components, 3u);
  EXPECT_EQ(q.euler_characteristic, 6);
  const double volume = 4.0 / 3.0 * M_PI * (1 - 0.216 + 0.027);
  EXPECT_NEAR(q.signed_volume, volume, 0.06 * volume);
}

TEST(NestedStream, StraySamplesBelowTheSurfaceStartNoPass) {
  std::vector<Vec3> points = random_on_sphere(3000, 5, 1.0);
  const std::vector<Vec3> strays = random_on_sphere(40, 6, 0.97);
  points.insert(points.end(), strays.begin(), strays.end());
  points = sorted_along(points, Axis::z);
  ASSERT_EQ(handed_on_in_core(points), 0u);
  const PatchChecker got = stream(points, equal_slices(points.size(), 10), nested_stream(points, Axis::z, true, 0));
  EXPECT_EQ(got.stats.nested_points, 0u);
  EXPECT_EQ(got.stats.nested_passes, 0u);
  EXPECT_TRUE(got.triangles == in_core(points, core::SurfaceMode::surface, core::kDefaultPocketRatio));
}

TEST(NestedStream, BoundedRegimeGivesTwoClosedSurfaces) {
  const std::vector<Vec3> points = nested_spheres({6000, 1500}, {1.0, 0.5}, Axis::x);
  const std::multiset<Triangle> expected = in_core(points, nested_in_core());
  const PatchChecker got = stream(points, equal_slices(points.size(), 20), nested_stream(points, Axis::x, true, 2));
  EXPECT_GT(got.before_finish, 0u) << "nothing emitted before the end";
  const core::MeshQuality q = core::evaluate_mesh(mesh_of(got.triangles));
  EXPECT_EQ(q.components, 2u);
  EXPECT_EQ(q.euler_characteristic, 4);
  EXPECT_EQ(q.boundary_edges, 0u);
  EXPECT_EQ(q.non_manifold_edges, 0u);
  EXPECT_EQ(q.inconsistent_edges, 0u);
  EXPECT_EQ(got.stats.nested_passes, 1u);
  EXPECT_GT(got.stats.evicted_vertices, 0u);
  EXPECT_LE(differing(got.triangles, expected), expected.size() / 1000) << differing(got.triangles, expected);
}

TEST(NestedStream, RawModeHasNoNestedPass) {
  // As in-core, the passes belong to the default surface.
  const std::vector<Vec3> points = nested_spheres({1500, 400}, {1.0, 0.5}, Axis::z);
  streaming::StreamOptions o = nested_stream(points, Axis::z, true, 0);
  o.mode = core::SurfaceMode::raw;
  const PatchChecker got = stream(points, equal_slices(points.size(), 5), o);
  EXPECT_EQ(got.stats.nested_points, 0u);
  EXPECT_TRUE(got.triangles == in_core(points, core::SurfaceMode::raw, core::kDefaultPocketRatio));
}

}  // namespace
}  // namespace convect::test
