// The --raw definition checked against an independent brute-force implementation
// (brute_force_convection.hpp) on random, degenerate and real inputs.
#include <gtest/gtest.h>

#include "brute_force_convection.hpp"
#include "convect/core/convection.hpp"
#include "convect/core/error.hpp"
#include "convect/core/predicates.hpp"
#include "convect/core/reconstruct.hpp"
#include "convect/core/surface_normals.hpp"
#include "test_points.hpp"

namespace convect::test {
namespace {

/// The triangles of `mesh` by coordinates, rotation-canonical, as a sorted multiset.
std::multiset<CoordTriangle> canonical_triangles(const core::Mesh& mesh) {
  std::multiset<CoordTriangle> out;
  for (const core::Triangle& t : mesh.triangles) {
    CoordTriangle c;
    for (int i = 0; i < 3; ++i) {
      const Vec3& p = mesh.vertices[t[i]];
      c[i] = {p.x, p.y, p.z};
    }
    out.insert(canonical(c));
  }
  return out;
}

/// Checks the raw result against the definition, and the closed surface (`--closed`, before its
/// manifold split, which keeps coordinates) against the raw one without its thin facets and
/// bubbles.
/// Returns the definition's result.
RawResult expect_matches_definition(const std::vector<Vec3>& points, double pocket_ratio, int k = 4) {
  const RawResult expected = brute_force_raw(points, pocket_ratio, k, core::kDefaultBubbleCells);
  core::ReconstructionOptions o;
  o.mode = core::SurfaceMode::raw;
  o.pocket_ratio = pocket_ratio;
  o.pocket_k = k;
  const core::Reconstruction r = core::reconstruct(points, o);
  std::multiset<CoordTriangle> all = expected.surface;
  all.insert(expected.thin.begin(), expected.thin.end());
  const std::multiset<CoordTriangle> got = canonical_triangles(r.mesh);
  EXPECT_EQ(r.stats.thin_facets, expected.thin.size());
  EXPECT_EQ(got.size(), all.size());
  EXPECT_TRUE(got == all) << "engine and definition differ (" << got.size() << " vs " << all.size() << " triangles)";
  o.mode = core::SurfaceMode::surface;
  o.thin_parts = core::ThinParts::drop;
  const core::Reconstruction s = core::reconstruct(points, o);
  std::multiset<CoordTriangle> kept = expected.surface;
  for (const CoordTriangle& t : expected.bubble) kept.erase(kept.find(t));
  EXPECT_EQ(s.stats.bubble_triangles, expected.bubble.size());
  EXPECT_TRUE(canonical_triangles(s.mesh) == kept) << "default surface and definition differ";
  o.bubble_cells = 0;  // bubbles kept
  EXPECT_TRUE(canonical_triangles(core::reconstruct(points, o).mesh) == expected.surface);
  return expected;
}

TEST(RawConvection, MatchesDefinitionOnRandomCubePoints) {
  for (unsigned seed = 1; seed <= 3; ++seed) expect_matches_definition(random_in_cube(400, seed), 0);
}

TEST(RawConvection, MatchesDefinitionOnRandomCubePointsWithDensityRule) {
  for (unsigned seed = 1; seed <= 3; ++seed) expect_matches_definition(random_in_cube(400, seed), 2.5);
}

TEST(RawConvection, MatchesDefinitionOnNoisyTorus) {
  expect_matches_definition(random_on_torus(1500, 7, 1.0, 0.35, 0.002), 0);
  expect_matches_definition(random_on_torus(1500, 7, 1.0, 0.35, 0.002), 3.0);
  expect_matches_definition(random_on_torus(1500, 8, 1.0, 0.35, 0.0), 1.5, 6);
}

TEST(RawConvection, MatchesDefinitionOnThinPatch) {
  expect_matches_definition(random_patch(600, 3, 0.01), 0);
  expect_matches_definition(random_patch(600, 3, 0.01), 2.0);
}

TEST(RawConvection, MatchesDefinitionOnRegularGrid) {
  expect_matches_definition(grid(6), 0);
  expect_matches_definition(grid(6), 2.1);
  expect_matches_definition(cube_surface_grid(6), 0);
  expect_matches_definition(cube_surface_grid(6), 2.1);
}

TEST(RawConvection, MatchesDefinitionOnCosphericalPoints) {
  const auto points = integer_sphere(50);  // 90 integer points, all on one sphere
  ASSERT_GT(points.size(), 50u);
  expect_matches_definition(points, 0);
  expect_matches_definition(points, 2.1);
}

class RawConvectionOnDataset : public ::testing::TestWithParam<const char*> {};

TEST_P(RawConvectionOnDataset, MatchesDefinition) {
  const auto points = dataset(GetParam());
  // Every dataset has bubbles under the plain test (1 to 5 of them, measured): the rule is exercised.
  EXPECT_GT(expect_matches_definition(points, 0).bubble.size(), 0u);
  expect_matches_definition(points, 2.0);
}

INSTANTIATE_TEST_SUITE_P(Shared, RawConvectionOnDataset,
                         ::testing::Values("triceratops.off", "knot2.off", "mech-holes-shark.off", "kitten.xyz",
                                           "blobby.xyz"));

TEST(PackedHalfFacet, GivesBackEveryCellAndIndex) {
  // The front and the rejected list hold half-facets packed in one word: each comes back as it
  // went in, infinite cells too.
  const auto points = random_in_cube(200, 3);
  core::Delaunay dt;
  for (const Vec3& p : points) dt.insert(core::Point(p.x, p.y, p.z));
  std::size_t checked = 0;
  for (auto c = dt.all_cells_begin(); c != dt.all_cells_end(); ++c)
    for (int i = 0; i < 4; ++i) {
      const core::HalfFacet h{c, i};
      const core::PackedHalfFacet packed(h);
      EXPECT_EQ(packed.cell(), h.cell);
      EXPECT_TRUE(packed.unpack() == h);
      ++checked;
    }
  EXPECT_EQ(checked, 4 * (dt.number_of_cells()));
}

TEST(RawConvection, DuplicatesAreMergedAndCounted) {
  auto points = random_on_sphere(300, 5);
  const std::size_t n = points.size();
  for (std::size_t i = 0; i < 40; ++i) points.push_back(points[i * 7]);
  core::ReconstructionOptions o;
  o.mode = core::SurfaceMode::raw;
  const core::Reconstruction with = core::reconstruct(points, o);
  points.resize(n);
  const core::Reconstruction without = core::reconstruct(points, o);
  EXPECT_EQ(with.stats.duplicates_merged, 40u);
  EXPECT_EQ(with.stats.vertices, n);
  EXPECT_EQ(with.input_index, without.input_index);  // first occurrences are kept
  EXPECT_EQ(canonical_triangles(with.mesh), canonical_triangles(without.mesh));
}

TEST(RawConvection, OutputVerticesAreUsedInputPointsInInputOrder) {
  const auto points = random_on_torus(800, 11);
  const core::Reconstruction r = core::reconstruct(points, {});
  ASSERT_EQ(r.mesh.vertices.size(), r.input_index.size());
  for (std::size_t i = 0; i < r.input_index.size(); ++i) {
    EXPECT_EQ(r.mesh.vertices[i], points[r.input_index[i]]);
    if (i > 0) {
      EXPECT_LT(r.input_index[i - 1], r.input_index[i]);
    }
  }
  std::vector<bool> used(r.mesh.vertices.size(), false);
  for (const auto& t : r.mesh.triangles)
    for (auto v : t) used[v] = true;
  EXPECT_EQ(std::count(used.begin(), used.end(), false), 0);
}

TEST(DefaultSurface, NormalsAreThoseOfTheSplitMeshFans) {
  // reconstruct() computes the normals before the manifold split, on another thread, and again
  // for the vertices the split copies: the result is vertex_normals of the final mesh, bit for bit.
  core::ReconstructionOptions o;
  const core::Reconstruction r = core::reconstruct(dataset("knot2.off"), o);
  ASSERT_GT(r.stats.split_vertices, 0u);  // measured 130
  const std::vector<core::Vec3> expected = core::vertex_normals(r.mesh);
  ASSERT_EQ(r.mesh.normals.size(), expected.size());
  for (std::size_t v = 0; v < expected.size(); ++v) {
    ASSERT_EQ(r.mesh.normals[v].x, expected[v].x) << v;
    ASSERT_EQ(r.mesh.normals[v].y, expected[v].y) << v;
    ASSERT_EQ(r.mesh.normals[v].z, expected[v].z) << v;
  }
}

// Scaffolding points (streaming, bounded regime) are not samples: a facet through one always
// opens, and a sample facet opens exactly when a sample lies strictly inside its half-ball on the
// hidden side, whatever scaffolding lies there too. Checked on every half-facet against a scan of
// all samples; the search through the cells gives way to a pass over the vertices for large balls
// (more cells than a quarter of the vertices), and both ways are taken here.
TEST(ScaffoldConvection, OpensByTheSamplesAlone) {
  std::vector<Vec3> points = random_in_cube(300, 11);
  core::Delaunay dt;
  for (std::size_t i = 0; i < points.size(); ++i) {
    core::Vertex_handle v = dt.insert(core::Point(points[i].x, points[i].y, points[i].z));
    v->info().id = static_cast<std::uint32_t>(i);
    v->info().scaffold = i % 5 == 0;
  }
  core::Convection convection(dt, {});
  std::size_t scaffold_apex_inside = 0, opened = 0, scans_taken = 0;
  for (auto c = dt.finite_cells_begin(); c != dt.finite_cells_end(); ++c) {
    for (int i = 0; i < 4; ++i) {
      const core::HalfFacet h{c, i};
      if (dt.is_infinite(h.hidden())) continue;
      bool through_scaffold = false;
      for (int k = 0; k < 3; ++k) through_scaffold = through_scaffold || h.vertex(k)->info().scaffold;
      const core::Point &a = h.vertex(0)->point(), &b = h.vertex(1)->point(), &p = h.vertex(2)->point();
      core::Vertex_handle apex = h.hidden()->vertex(h.hidden()->index(c));
      const CGAL::Orientation side = CGAL::orientation(a, b, p, apex->point());
      bool sample_inside = false;
      for (auto v = dt.finite_vertices_begin(); v != dt.finite_vertices_end(); ++v)
        sample_inside = sample_inside || (!v->info().scaffold && CGAL::orientation(a, b, p, v->point()) == side &&
                                          core::in_diametral_sphere(a, b, p, v->point()));
      if (!through_scaffold && apex->info().scaffold && core::in_diametral_sphere(a, b, p, apex->point()))
        ++scaffold_apex_inside;
      const bool expected = through_scaffold || sample_inside;
      opened += expected;
      const std::uint64_t scans = convection.counts().half_ball_scans;
      ASSERT_EQ(convection.openable(h) == core::Convection::Openness::yes, expected);
      scans_taken += convection.counts().half_ball_scans > scans;
    }
  }
  // The interesting case, a scaffold apex inside the ball, occurred often enough to matter.
  EXPECT_GT(scaffold_apex_inside, 20u);
  EXPECT_GT(scans_taken, 0u);
  EXPECT_LT(scans_taken, scaffold_apex_inside);
  EXPECT_GT(opened, 0u);
}

// The half-ball question put to every vertex (the search's way for large balls), against the
// definition without its shortcut (the distance bound before the exact tests): the triangulation's
// facets on either side, and a sliver beside each (a ball larger than the cube), with half the
// vertices scaffolding.
TEST(ScaffoldConvection, TheVertexScanFindsASampleExactlyWhenOneIsInTheHalfBall) {
  const std::vector<Vec3> points = random_in_cube(300, 17);
  core::Delaunay dt;
  for (std::size_t i = 0; i < points.size(); ++i)
    dt.insert(core::Point(points[i].x, points[i].y, points[i].z))->info().scaffold = i % 2 == 0;
  std::size_t found = 0, empty = 0;
  for (auto t = dt.finite_cells_begin(); t != dt.finite_cells_end(); ++t) {
    const core::Point &a = t->vertex(1)->point(), &b = t->vertex(2)->point();
    const core::Point slivers_corner = CGAL::midpoint(a, b) + CGAL::Vector_3<core::Kernel>(1e-3, -2e-3, 1e-3);
    for (const core::Point& c : {t->vertex(3)->point(), slivers_corner}) {
      for (const CGAL::Orientation side : {CGAL::POSITIVE, CGAL::NEGATIVE}) {
        bool inside = false;
        for (auto v = dt.finite_vertices_begin(); v != dt.finite_vertices_end(); ++v)
          inside = inside || (!v->info().scaffold && CGAL::orientation(a, b, c, v->point()) == side &&
                              core::in_diametral_sphere(a, b, c, v->point()));
        ASSERT_EQ(core::sample_in_half_ball_by_scan(dt, a, b, c, side), inside);
        ++(inside ? found : empty);
      }
    }
  }
  EXPECT_GT(found, 100u);
  EXPECT_GT(empty, 100u);
}

// The density rule on the largest rho of a facet's vertices, with some rho not known yet (the
// streaming engine's): one known rho large enough keeps the facet closed whatever the others turn
// out to be, so the answer is unknown only when no known one does and some is missing. Checked
// on every half-facet the Gabriel test keeps closed, against rho by a scan of all points.
TEST(DensityConvection, OneLargeRhoDecidesBeforeTheOthersAreKnown) {
  const std::vector<Vec3> points = random_in_cube(300, 5);
  const int k = 4;
  const double ratio = 1.5;
  core::Delaunay dt;
  std::vector<double> rho2(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    core::Vertex_handle v = dt.insert(core::Point(points[i].x, points[i].y, points[i].z));
    v->info().id = static_cast<std::uint32_t>(i);
    std::vector<double> d;
    for (std::size_t j = 0; j < points.size(); ++j)
      if (j != i) d.push_back(CGAL::squared_distance(v->point(), core::Point(points[j].x, points[j].y, points[j].z)));
    std::nth_element(d.begin(), d.begin() + (k - 1), d.end());
    rho2[i] = d[k - 1];
  }
  struct HalfKnown : core::DensitySource {
    const std::vector<double>& rho2;
    explicit HalfKnown(const std::vector<double>& r) : rho2(r) {}
    std::optional<double> squared_rho(core::Vertex_handle v) override {
      if (v->info().id % 3 == 0) return std::nullopt;
      return rho2[v->info().id];
    }
  } density(rho2);
  core::ConvectionParams params;
  params.pocket_ratio = ratio;
  params.pocket_k = k;
  core::Convection convection(dt, params, core::Convection::Regime::streaming, &density);
  std::size_t counts[3] = {0, 0, 0}, early_no = 0;
  for (auto c = dt.finite_cells_begin(); c != dt.finite_cells_end(); ++c) {
    for (int i = 0; i < 4; ++i) {
      const core::HalfFacet h{c, i};
      if (dt.is_infinite(h.hidden())) continue;
      const core::Point &a = h.vertex(0)->point(), &b = h.vertex(1)->point(), &p = h.vertex(2)->point();
      if (core::in_diametral_sphere(a, b, p, h.hidden()->vertex(h.hidden()->index(c))->point())) continue;
      const double radius2 = CGAL::squared_radius(a, b, p);
      bool kept_closed = false, missing = false;
      for (int m = 0; m < 3; ++m) {
        const std::uint32_t id = h.vertex(m)->info().id;
        if (id % 3 == 0)
          missing = true;
        else
          kept_closed = kept_closed || radius2 <= ratio * ratio * rho2[id];
      }
      const core::Convection::Openness expected = kept_closed ? core::Convection::Openness::no
                                                  : missing   ? core::Convection::Openness::unknown
                                                              : core::Convection::Openness::yes;
      ASSERT_EQ(convection.openable(h), expected);
      ++counts[static_cast<int>(expected)];
      early_no += kept_closed && missing;
    }
  }
  // Each answer occurred, and so did the early "no" of a facet with a rho missing.
  for (std::size_t n : counts) EXPECT_GT(n, 10u);
  EXPECT_GT(early_no, 10u);
}

}  // namespace
}  // namespace convect::test
