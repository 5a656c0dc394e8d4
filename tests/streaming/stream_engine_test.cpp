// The exact streaming regime: for every slicing, the union of the patches equals the in-core
// reconstruction triangle for triangle; patches never repeat a triangle, announce every vertex
// before or with its first use, and never use a retired vertex again.
#include "stream_test_support.hpp"

namespace convect::test {
namespace {

/// Returns the in-core default surface's bubble facet count (0 in raw mode).
std::uint64_t expect_equals_in_core(const std::vector<Vec3>& input, core::SurfaceMode mode, double ratio,
                                    Axis axis = Axis::z) {
  // Ids are stream positions and decide the orientation of thin facets: compare with the in-core
  // run on the points in stream order.
  const std::vector<Vec3> points = sorted_along(input, axis);
  std::uint64_t bubbles = 0;
  const std::multiset<Triangle> expected = in_core(points, mode, ratio, &bubbles);
  const std::vector<std::vector<std::size_t>> slicings = {
      {points.size()}, equal_slices(points.size(), 10), random_slices(points.size(), 1), random_slices(points.size(), 2)};
  for (const auto& sizes : slicings) {
    const PatchChecker got = stream(points, sizes, axis, mode, ratio);
    EXPECT_EQ(got.triangles.size(), expected.size()) << sizes.size() << " slices";
    EXPECT_TRUE(got.triangles == expected) << sizes.size() << " slices: streamed differs from in-core";
    EXPECT_EQ(got.stats.bubble_triangles, bubbles) << sizes.size() << " slices";
  }
  return bubbles;
}

TEST(ExactStream, EqualsInCoreOnNoisyTorusRaw) {
  expect_equals_in_core(random_on_torus(1500, 3, 1.0, 0.35, 0.003), core::SurfaceMode::raw, 0);
}

TEST(ExactStream, EqualsInCoreOnNoisyTorusDefault) {
  expect_equals_in_core(random_on_torus(1500, 4, 1.0, 0.35, 0.003), core::SurfaceMode::surface, 0, Axis::x);
}

TEST(ExactStream, EqualsInCoreWithDensityRule) {
  expect_equals_in_core(random_on_torus(1200, 5, 1.0, 0.35, 0.003), core::SurfaceMode::raw, 2.0, Axis::y);
  expect_equals_in_core(random_on_torus(1200, 5, 1.0, 0.35, 0.003), core::SurfaceMode::surface, 2.0);
}

TEST(ExactStream, EqualsInCoreOnOpenPatchAndCubeGrid) {
  expect_equals_in_core(random_patch(800, 6, 0.02), core::SurfaceMode::raw, 0, Axis::x);
  expect_equals_in_core(cube_surface_grid(5), core::SurfaceMode::raw, 0);
  expect_equals_in_core(cube_surface_grid(5), core::SurfaceMode::surface, 1.5);
}

TEST(ExactStream, EqualsInCoreWithOnePointSlices) {
  const auto points = sorted_along(random_on_torus(400, 9, 1.0, 0.35, 0.003), Axis::z);
  const std::multiset<Triangle> expected = in_core(points, core::SurfaceMode::raw, 0);
  const PatchChecker got = stream(points, std::vector<std::size_t>(points.size(), 1), Axis::z, core::SurfaceMode::raw, 0);
  EXPECT_TRUE(got.triangles == expected);
}

class ExactStreamOnDataset : public ::testing::TestWithParam<const char*> {};

TEST_P(ExactStreamOnDataset, EqualsInCore) {
  const auto points = dataset(GetParam());
  expect_equals_in_core(points, core::SurfaceMode::raw, 0);
  expect_equals_in_core(points, core::SurfaceMode::surface, 2.0, Axis::x);
  // The default surface: every dataset has bubbles (1 to 5, measured), dropped alike.
  EXPECT_GT(expect_equals_in_core(points, core::SurfaceMode::surface, 0, Axis::y), 0u);
}

INSTANTIATE_TEST_SUITE_P(Shared, ExactStreamOnDataset,
                         ::testing::Values("triceratops.off", "knot2.off", "mech-holes-shark.off", "kitten.xyz"));

TEST(ExactStream, OpenSheetIsEmittedBeforeTheEnd) {
  // Thin facets of an open sheet are certain as soon as both sides are swept and final.
  const auto points = sorted_along(random_patch(1500, 7, 0.01), Axis::x);
  const PatchChecker got = stream(points, equal_slices(points.size(), 20), Axis::x, core::SurfaceMode::raw, 0);
  EXPECT_GT(got.before_finish, got.triangles.size() / 3) << got.before_finish << " of " << got.triangles.size();
}

TEST(ExactStream, EvictsWhatNoDecisionCanReach) {
  // Behind the sweep, vertices whose cells have all their decisions made leave the
  // triangulation while the stream goes on; the result still equals the in-core one. (Points
  // filling a cube: their hull is certain early, so most cells settle behind the sweep.)
  const auto points = sorted_along(random_in_cube(3000, 8), Axis::x);
  const PatchChecker got = stream(points, equal_slices(points.size(), 30), Axis::x, core::SurfaceMode::raw, 0);
  EXPECT_TRUE(got.triangles == in_core(points, core::SurfaceMode::raw, 0));
  EXPECT_GT(got.last_slice.evicted_vertices, points.size() / 4);
  EXPECT_LT(got.stats.peak_vertices, points.size() * 3 / 4);
  EXPECT_EQ(got.stats.vertices + got.stats.evicted_vertices, points.size() - got.stats.duplicates_merged);
}

TEST(ExactStream, SheetsEqualInCore) {
  // --open and the default: each thin sheet is decided once complete, as in-core
  // (held_sheets.hpp), from the surface edges held while their vertices had not retired.
  for (const auto& [input, ratio] : {std::pair{random_patch(1500, 9, 0.0001), 8.0},
                                      std::pair{random_patch(1200, 10, 0.01), 0.0},
                                      std::pair{dataset("mech-holes-shark.off"), 8.0},
                                      std::pair{dataset("sphere_20k.xyz"), 8.0}}) {
    const std::vector<Vec3> points = sorted_along(input, Axis::x);
    for (core::ThinParts thin : {core::ThinParts::convect, core::ThinParts::automatic}) {
      const std::multiset<Triangle> expected = in_core(points, core::SurfaceMode::surface, ratio, nullptr, thin);
      for (const auto& sizes : {equal_slices(points.size(), 10), random_slices(points.size(), 3)}) {
        const PatchChecker got = stream(points, sizes, Axis::x, core::SurfaceMode::surface, ratio, true, 0, thin);
        EXPECT_GT(got.stats.thin_facets, 100u);
        EXPECT_TRUE(got.triangles == expected) << got.triangles.size() << " vs " << expected.size();
      }
    }
  }
}

TEST(ExactStream, SheetHolesAreFilledAsInCore) {
  // A 20k scan of the shark (open): the bubbles between the fronts of its two sides leave holes
  // in the sheet, which one side of each fills (core/bubble_sides.hpp), and small holes are
  // closed (core/hole_filling.hpp), with noise (0.05% of the diagonal) holes touching at vertices
  // too, and fins dropped; the stream holds the bubbles' facets with the sheets and decides them together once
  // complete, as in-core.
  for (double noise : {0.0, 0.0005}) {
    const auto points = scan_along_x("mech-holes-shark.off", 20000, 1, noise);
    const auto thin = core::ThinParts::automatic;
    const std::multiset<Triangle> expected =
        in_core(points, core::SurfaceMode::surface, core::kDefaultPocketRatio, nullptr, thin);
    for (const auto& sizes : {equal_slices(points.size(), 10), random_slices(points.size(), 4)}) {
      const PatchChecker got =
          stream(points, sizes, Axis::x, core::SurfaceMode::surface, core::kDefaultPocketRatio, true, 0, thin);
      EXPECT_GT(got.stats.bubble_sides, 10u);
      EXPECT_LT(got.stats.bubble_sides, got.stats.bubble_triangles);
      EXPECT_GT(got.stats.hole_fillers, noise > 0 ? 100u : 0u);
      if (noise > 0) {
        EXPECT_GT(got.stats.sheet_fins, 10u);
      }
      EXPECT_TRUE(got.triangles == expected) << got.triangles.size() << " vs " << expected.size();
    }
    if (noise == 0) {  // before the manifold split
      EXPECT_EQ(core::evaluate_mesh(mesh_of(expected)).inconsistent_edges, 0u);
    }
  }
}

TEST(BoundedStreamSheets, ASheetIsWrittenBeforeItEnds) {
  // Two open patches one after the other along the axis. The bounded regime lets their vertices
  // retire before the end (in the exact regime the cells joining the two patches keep them) and
  // writes each sheet in parts as its facets settle, the rest holding the edges it shares with
  // them (held_sheets.hpp, take_settled): most triangles come out before the end, near in-core
  // (the parts' edges toward the rest stop the convection on thin parts, which the rims show),
  // manifold and oriented alike across the parts.
  std::vector<Vec3> points = random_patch(1500, 12, 0.0001);
  for (Vec3 p : random_patch(1500, 13, 0.0001)) points.push_back({p.x + 3, p.y, p.z});
  points = sorted_along(points, Axis::x);
  for (core::ThinParts thin : {core::ThinParts::convect, core::ThinParts::automatic}) {
    const std::multiset<Triangle> expected = in_core(points, core::SurfaceMode::surface, 8, nullptr, thin);
    const PatchChecker got =
        stream(points, equal_slices(points.size(), 20), Axis::x, core::SurfaceMode::surface, 8, true, 2, thin);
    EXPECT_LE(differing(got.triangles, expected), expected.size() / 100) << got.triangles.size() << " vs " << expected.size();
    EXPECT_GT(got.stats.thin_kept, 2000u);
    EXPECT_GT(got.stats.sheet_parts, 2u);
    EXPECT_GT(got.before_finish, got.triangles.size() * 2 / 3);
    const core::MeshQuality q = core::evaluate_mesh(mesh_of(got.triangles));
    EXPECT_EQ(q.non_manifold_edges, 0u);
    EXPECT_EQ(q.inconsistent_edges, 0u);
    EXPECT_EQ(q.components, core::evaluate_mesh(mesh_of(expected)).components);
  }
}

TEST(BoundedStreamSheets, ATerrainStreamsAsOneOrientedSheet) {
  // A wavy height field four times as long as it is wide, swept along its length: one sheet as
  // long as the stream, which the exact rule would hold to the end. Written in parts, as one
  // sheet facing up (core::orient_sheets), near in-core.
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<Vec3> points(8000);
  for (Vec3& p : points) {
    const double x = 4 * u(rng), y = u(rng);
    p = {x, y, 0.1 * std::sin(3 * x) * std::cos(2 * y)};
  }
  points = sorted_along(points, Axis::x);
  const auto thin = core::ThinParts::automatic;
  const std::multiset<Triangle> expected = in_core(points, core::SurfaceMode::surface, 8, nullptr, thin);
  const PatchChecker got =
      stream(points, equal_slices(points.size(), 40), Axis::x, core::SurfaceMode::surface, 8, true, 2, thin);
  EXPECT_GT(got.stats.sheet_parts, 5u);
  EXPECT_GT(got.before_finish, got.triangles.size() * 3 / 4);
  EXPECT_LE(differing(got.triangles, expected), expected.size() / 200) << got.triangles.size() << " vs " << expected.size();
  // Where a part meets the rest the sheet rules can leave three triangles on an edge (4 edges
  // here, none in-core), which the writer's split cuts (patch_writer.hpp).
  const core::MeshQuality q = core::evaluate_mesh(mesh_of(got.triangles));
  EXPECT_LE(q.non_manifold_edges, expected.size() / 1000);
  EXPECT_EQ(q.inconsistent_edges, 0u);
  EXPECT_EQ(q.components, 1u);
  EXPECT_GT(q.signed_volume, 0);  // up: the volume under the sheet's normal counts positive
}

TEST(ExactStream, DensityRuleSurvivesEviction) {
  // A freed vertex may be among the k nearest neighbours of a vertex whose rho is not final yet:
  // the vertices that stay keep their distances to it, so rho and the result stay exact (the
  // keeping itself is tested in streaming_density_test.cpp; on this input every rho the density
  // tests need is known before its neighbours leave).
  for (double ratio : {2.0, 5.0}) {
    const auto points = sorted_along(random_patch(1500, 8, 0.01), Axis::x);
    const PatchChecker got = stream(points, equal_slices(points.size(), 20), Axis::x, core::SurfaceMode::raw, ratio);
    EXPECT_GT(got.stats.evicted_vertices, points.size() / 4) << ratio;
    EXPECT_TRUE(got.triangles == in_core(points, core::SurfaceMode::raw, ratio)) << ratio;
  }
}

}  // namespace
}  // namespace convect::test
