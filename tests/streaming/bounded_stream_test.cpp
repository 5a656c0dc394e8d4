// The bounded streaming regime: decisions that wait longer than the horizon are forced
// (refinement with scaffolding points, sealing by force), so that patches arrive while the
// stream goes on and memory follows the active band. Checked against the definition of a good
// surface (closed, manifold, oriented), against the in-core result, and against the exact regime
// on the same input.
#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "convect/core/mesh_io.hpp"
#include "stream_test_support.hpp"
#include "surface_sampler.hpp"

namespace convect::test {
namespace {

/// A closed capsule along x: a cylinder of the given length and radius with hemispherical caps.
std::vector<Vec3> random_on_capsule(std::size_t n, unsigned seed, double length, double radius) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  std::normal_distribution<double> g(0, 1);
  const double side = 2 * M_PI * radius * length, caps = 4 * M_PI * radius * radius;
  std::vector<Vec3> p(n);
  for (Vec3& q : p) {
    if (u(rng) < side / (side + caps)) {
      const double a = 2 * M_PI * u(rng);
      q = {length * u(rng), radius * std::cos(a), radius * std::sin(a)};
    } else {
      Vec3 d{g(rng), g(rng), g(rng)};
      d = core::scale(d, radius / core::norm(d));
      q = {d.x < 0 ? d.x : d.x + length, d.y, d.z};
    }
  }
  return p;
}

/// The stream's defaults (bounded regime, default surface) for points swept along x.
streaming::StreamOptions defaults_along_x(const std::vector<Vec3>& points) {
  streaming::StreamOptions o;
  o.bounds = bounding_box(points);
  o.axis = Axis::x;
  o.pocket_ratio = core::kDefaultPocketRatio;
  return o;
}

/// The stream of `points` along x at the defaults, and again with --horizon-depth `depth`.
std::pair<PatchChecker, PatchChecker> at_default_and_depth(const std::vector<Vec3>& points,
                                                           const std::vector<std::size_t>& slices, double depth) {
  streaming::StreamOptions o = defaults_along_x(points);
  PatchChecker usual = stream(points, slices, o);
  o.horizon_depth = depth;
  return {std::move(usual), stream(points, slices, o)};
}

/// An area-weighted scan (seed 3) of the shared triceratops, `n` points sorted along x.
std::vector<Vec3> triceratops_scan(std::size_t n) {
  const core::Mesh model = core::read_mesh(std::string(CONVECT_DATASETS_DIR) + "/triceratops.off");
  tools::SampleOptions sampling;
  sampling.points = n;
  sampling.seed = 3;
  return sorted_along(tools::sample_mesh(model, sampling, nullptr), Axis::x);
}

void expect_closed_manifold(const PatchChecker& got, std::int64_t euler) {
  const core::MeshQuality q = core::evaluate_mesh(mesh_of(got.triangles));
  EXPECT_EQ(q.boundary_edges, 0u);
  EXPECT_EQ(q.non_manifold_edges, 0u);
  EXPECT_EQ(q.inconsistent_edges, 0u);
  EXPECT_EQ(q.euler_characteristic, euler);
  EXPECT_GT(q.signed_volume, 0);
}

TEST(BoundedStream, ClosedTorusStaysClosedAndMatchesInCore) {
  const auto points = sorted_along(random_on_torus(4000, 21, 1.0, 0.35, 0.002), Axis::x);
  const std::multiset<Triangle> expected = in_core(points, core::SurfaceMode::surface, 0);
  for (unsigned lag : {1u, 2u, 4u}) {
    SCOPED_TRACE("max_lag " + std::to_string(lag));
    const PatchChecker got =
        stream(points, equal_slices(points.size(), 40), Axis::x, core::SurfaceMode::surface, 0, true, lag);
    expect_closed_manifold(got, 0);
    // Measured: 10 of 8,000 either way (a small bubble of the in-core result is swept).
    EXPECT_LE(differing(got.triangles, expected), expected.size() / 500) << differing(got.triangles, expected);
    // Scaffolding never reaches the output: every vertex is an input point.
    for (const auto& [id, position] : got.announced) ASSERT_LT(id, points.size());
    // Scaffolding above the bound went before later slices, its holes refilled in one go each
    // time (hole_refill.hpp), the output above unharmed (measured: 37, 37 and 23 points).
    EXPECT_GT(got.stats.scaffold_removed, 0u);
    EXPECT_EQ(got.stats.scaffold_refills_refused, 0u);
    // Every eviction rebuild copied the cells that stay: the hull is the box's corners and the
    // scaffolding on its faces, which stays (cell_archive.hpp).
    EXPECT_GT(got.stats.eviction_rebuilds, 0u);
    EXPECT_EQ(got.stats.rebuilds_triangulated, 0u);
  }
}

TEST(BoundedStream, WithoutRefinementOnlySealingIsForced) {
  // --no-refinement, to measure what refinement buys: no scaffolding beyond the box's corners,
  // and the surface keeps its guarantees.
  const auto points = sorted_along(random_on_torus(4000, 21, 1.0, 0.35, 0.002), Axis::x);
  const auto slices = equal_slices(points.size(), 40);
  const PatchChecker with = stream(points, slices, Axis::x, core::SurfaceMode::surface, 0, true, 2);
  const PatchChecker without =
      stream(points, slices, Axis::x, core::SurfaceMode::surface, 0, true, 2, core::ThinParts::drop, false);
  EXPECT_GT(with.stats.scaffold_inserted, 0u);
  EXPECT_EQ(without.stats.scaffold_inserted, 0u);
  EXPECT_GT(without.stats.forced_seals, 0u);
  expect_closed_manifold(without, 0);
}

TEST(BoundedStream, TheInsideSealedBeforeItIsFinalStaysSealed) {
  // Behind the horizon, the inside's cells that no chain from the waiting front reaches are
  // sealed before they are final, so their vertices retire; a later point that destroys such a
  // cell must leave sealed cells where a facet was written against it or a retired vertex lies
  // (the collector checks that no retired vertex is used again and no triangle comes twice).
  const auto points = sorted_along(random_on_torus(20000, 23, 1.0, 0.35), Axis::x);
  const std::multiset<Triangle> expected = in_core(points, core::SurfaceMode::surface, core::kDefaultPocketRatio);
  const PatchChecker got = stream(points, equal_slices(points.size(), 20), Axis::x, core::SurfaceMode::surface,
                                  core::kDefaultPocketRatio, true, 2, core::ThinParts::automatic);
  EXPECT_GT(got.stats.sealed_unfinished, 0u);
  EXPECT_GT(got.stats.resealed, 0u);
  expect_closed_manifold(got, 0);
  EXPECT_LE(differing(got.triangles, expected), expected.size() / 1000) << differing(got.triangles, expected);
}

TEST(BoundedStream, AnInsideNoSealedCellTouchesIsFoundFromItsSurface) {
  // A sphere's samples are cospherical: every cell inside has the sphere for circumsphere, none
  // is final before the sphere ends, and no sealed cell touches them. Found from the surface,
  // the inside behind the horizon is sealed as it stands (seal_behind_surface), its samples leave.
  // Every facet inside closes toward the centre, so only the regions linked both ways are larger
  // than a dent: with the links from one side alone, seed 1 held every sample (peak 21,242
  // vertices); seed 5 peaked at 7,034, its links from one side making one large region by chance.
  for (const unsigned seed : {1u, 5u}) {
    SCOPED_TRACE(seed);
    const auto points = sorted_along(random_on_sphere(20000, seed), Axis::x);
    const std::multiset<Triangle> expected = in_core(points, core::SurfaceMode::surface, core::kDefaultPocketRatio);
    const PatchChecker got = stream(points, equal_slices(points.size(), 40), defaults_along_x(points));
    EXPECT_GT(got.stats.sealed_behind_surface, 0u);
    // Measured 4,501 (seed 1) and 4,196 (seed 5) vertices at the peak. The samples held behind
    // the horizon (1,951 and 1,587) are all next to cells with scaffolding, which stay unsealed
    // so that no facet through scaffolding is written.
    const streaming::StreamStats::Holders& held = got.stats.peak_held_by;
    EXPECT_LT(got.stats.peak_vertices, points.size() / 4);
    EXPECT_LT((held.behind_horizon - held.scaffolding_behind_horizon) * 10, held.cell_not_final);
    // Triangles come two slices after their points (median): three when seal_inside() seals only
    // the cells wholly behind the horizon, not those that straddle it (measured, both seeds).
    EXPECT_LE(got.stats.lag_median, 2u);
    expect_closed_manifold(got, 2);
    EXPECT_LE(differing(got.triangles, expected), expected.size() / 1000) << differing(got.triangles, expected);
  }
}

class BoundedStreamOnCapsule : public ::testing::TestWithParam<double> {};

TEST_P(BoundedStreamOnCapsule, EmitsWhileStreamingWhereTheExactRegimeWaits) {
  // A closed object: the exact regime can seal its inside only once it is complete; the bounded
  // regime seals it by force behind the horizon, so patches arrive and vertices leave. With the
  // density rule the inside's large facets open, so the inside is one region reaching the newest
  // slice: the cells final since before the horizon are sealed all the same.
  const double ratio = GetParam();
  const auto points = sorted_along(random_on_capsule(6000, 22, 8.0, 0.5), Axis::x);
  const auto slices = equal_slices(points.size(), 60);
  const PatchChecker exact = stream(points, slices, Axis::x, core::SurfaceMode::surface, ratio, true, 0);
  const PatchChecker bounded = stream(points, slices, Axis::x, core::SurfaceMode::surface, ratio, true, 2);
  EXPECT_LT(exact.before_finish, exact.triangles.size() / 10);
  EXPECT_GT(bounded.before_finish, bounded.triangles.size() * 8 / 10);
  EXPECT_GT(bounded.last_slice.forced_seals, 0u);
  EXPECT_GT(exact.stats.peak_vertices, points.size() * 9 / 10);
  // Measured 618 (ratio 0) and 543 (5) of 6,000 held at the peak; 740 at both while only the
  // regions linked from one side were sealed behind the surface (seal_behind_surface), and
  // 1,657 while an eviction's fillers next to swept cells kept their vertices from going.
  EXPECT_LT(bounded.stats.peak_vertices, points.size() / 5);
  // The peak's parts: done and waiting for the rebuild, still to retire, and the rest (retired
  // samples whose cells are not all done, scaffolding not done): measured 181 and 387 of 618 at
  // ratio 0.
  // The exact regime's peak is samples still to retire (5,703 of 6,000, the other 297 waiting
  // for the rebuild).
  EXPECT_GT(bounded.stats.peak_evictable, 0u);
  EXPECT_GT(bounded.stats.peak_unretired, 0u);
  EXPECT_LE(bounded.stats.peak_evictable + bounded.stats.peak_unretired, bounded.stats.peak_vertices);
  EXPECT_EQ(exact.stats.peak_evictable + exact.stats.peak_unretired, exact.stats.peak_vertices);
  EXPECT_GT(exact.stats.peak_unretired, points.size() * 9 / 10);
  // What keeps those still to retire, each counted once, the three adding up (else retire()
  // missed one). Every sample of a capsule lies on its convex hull, whose cells the exact regime
  // leaves waiting to the end (the hull still grows): all have a cell not final. The bounded
  // regime's box corners close the hull at once; measured at ratio 0 (5): 312 (378) held by a
  // cell not final, 243 (266) of them next to scaffolding, and 75 (22) by a final cell not swept
  // or sealed.
  for (const PatchChecker* run : {&exact, &bounded}) {
    const streaming::StreamStats::Holders& h = run->stats.peak_held_by;
    EXPECT_EQ(h.cell_not_final + h.cell_unswept + h.facet_undecided, run->stats.peak_unretired);
  }
  EXPECT_EQ(exact.stats.peak_held_by.cell_not_final, exact.stats.peak_unretired);
  EXPECT_EQ(exact.stats.peak_held_by.behind_horizon, 0u);  // no horizon
  // Some of the bounded regime's are older than the horizon (measured 65 of 312 at ratio 0, 112
  // of 378 at 5, 58 and 59 of them next to scaffolding): the cells there wait for the bound to
  // pass their circumspheres.
  EXPECT_GT(bounded.stats.peak_held_by.behind_horizon, 0u);
  EXPECT_LT(bounded.stats.peak_held_by.behind_horizon, bounded.stats.peak_held_by.cell_not_final);
  EXPECT_GT(bounded.stats.peak_held_by.scaffolding, 0u);
  EXPECT_LT(bounded.stats.peak_held_by.scaffolding, bounded.stats.peak_held_by.cell_not_final);
  const std::uint64_t both = bounded.stats.peak_held_by.scaffolding_behind_horizon;
  EXPECT_LE(both, std::min(bounded.stats.peak_held_by.scaffolding, bounded.stats.peak_held_by.behind_horizon));
  EXPECT_EQ(exact.stats.peak_held_by.scaffolding_behind_horizon, 0u);
  EXPECT_GE(bounded.stats.peak_scaffolding, 8u);  // the box's corners at least
  EXPECT_EQ(exact.stats.peak_scaffolding, 0u);
  EXPECT_GT(bounded.stats.peak_held_by.cell_unswept, 0u);
  EXPECT_EQ(exact.stats.forced_seals + exact.stats.forced_decisions + exact.stats.scaffold_inserted, 0u);
  expect_closed_manifold(bounded, 2);
  EXPECT_LE(differing(bounded.triangles, exact.triangles), exact.triangles.size() / 1000);
  // Triangles come a few slices after their points (measured median 2, max 7 of 61 slices) where
  // the exact regime holds most of them to the end (median 27).
  EXPECT_LE(bounded.stats.lag_median, 3u);
  EXPECT_LE(bounded.stats.lag_max, 10u);
  EXPECT_GE(exact.stats.lag_median, 20u);
}

INSTANTIATE_TEST_SUITE_P(PocketRatios, BoundedStreamOnCapsule, ::testing::Values(0.0, core::kDefaultPocketRatio));

TEST(BoundedStream, ADeeperHorizonHoldsMoreAndLagsMore) {
  // --horizon-depth: the horizon lies at least that fraction of the diagonal behind the newest
  // slice. On this capsule ten sample spacings (0.35) exceed 0.5% of the diagonal (0.05); a
  // quarter of the diagonal (2.3, 17 slices) keeps decisions waiting longer, and the vertices with them
  // (measured: peak 740 and 2,431 vertices, lag median 3 and 7, forced seals 701 and 0; with the
  // density rule on the smallest rho of a facet's vertices, until the twenty-second session,
  // 740 and 3,062, 2 and 9, 35,345 and 0).
  const auto points = sorted_along(random_on_capsule(6000, 22, 8.0, 0.5), Axis::x);
  const auto [usual, deep] = at_default_and_depth(points, equal_slices(points.size(), 60), 0.25);
  EXPECT_GT(deep.stats.peak_vertices, usual.stats.peak_vertices * 3);
  EXPECT_GT(deep.stats.lag_median, usual.stats.lag_median + 3);
  EXPECT_LT(deep.stats.forced_seals, usual.stats.forced_seals);
  expect_closed_manifold(usual, 2);
  expect_closed_manifold(deep, 2);
  streaming::StreamOptions o = defaults_along_x(points);
  for (double bad : {-0.01, 1.5, std::numeric_limits<double>::quiet_NaN()}) {
    o.horizon_depth = bad;
    EXPECT_THROW(streaming::StreamEngine{o}, core::InvalidInput) << bad;
  }
}

TEST(BoundedStream, TheSampleSpacingIsTheDistanceToTheNearestLoadedSample) {
  // The horizon's depth is counted in sample spacings (kHorizonSpacings): the mean distance from
  // a new sample to its nearest sample loaded so far, measured on part of each slice. Against
  // the mean over every sample by brute force.
  const auto points = sorted_along(random_on_capsule(6000, 23, 8.0, 0.5), Axis::x);
  const auto slices = equal_slices(points.size(), 60);
  double sum = 0;
  std::size_t end = 0, counted = 0;
  for (std::size_t size : slices) {
    const std::size_t begin = end;
    end += size;
    for (std::size_t i = begin; i < end; ++i) {
      double nearest = std::numeric_limits<double>::infinity();
      for (std::size_t j = 0; j < end; ++j)
        if (j != i) nearest = std::min(nearest, core::norm(core::sub(points[i], points[j])));
      sum += nearest, ++counted;
    }
  }
  const double expected = sum / double(counted);
  const PatchChecker got = stream(points, slices, defaults_along_x(points));
  EXPECT_NEAR(got.stats.sample_spacing, expected, 0.1 * expected);
}

TEST(BoundedStream, TheHorizonKeepsAtMost27SpacingsOnADenseScan) {
  // A long thin capsule, densely sampled (spacing about diagonal / 7,800) in thin slices (about
  // 10 spacings): 0.5% of the diagonal is about 39 spacings, and the horizon keeps only 27
  // (kHorizonSpacings); --horizon-depth 0.005 restores the 0.5%, which holds more samples in
  // front of the horizon and lags more (measured: peak 645 and 900 vertices, lag max 15 and
  // 21; 8 and 0 of 100k triangles differing from in-core, both within the 0.1% allowed).
  const auto points = sorted_along(random_on_capsule(50000, 24, 100.0, 0.05), Axis::x);
  const auto [capped, share] = at_default_and_depth(points, equal_slices(points.size(), 800), 0.005);
  const streaming::Box box = bounding_box(points);
  const double diagonal = core::norm(core::sub(box.max, box.min));
  ASSERT_LT(streaming::kHorizonSpacings * capped.stats.sample_spacing, 0.75 * streaming::kHorizonDiagonalShare * diagonal);
  EXPECT_LT(capped.stats.peak_vertices, share.stats.peak_vertices);
  EXPECT_LT(capped.stats.lag_max, share.stats.lag_max);
  const std::multiset<Triangle> expected = in_core(points, core::SurfaceMode::surface, core::kDefaultPocketRatio);
  EXPECT_LE(differing(capped.triangles, expected), expected.size() / 1000);
  EXPECT_LE(differing(share.triangles, expected), expected.size() / 1000);
  for (const PatchChecker* got : {&capped, &share}) {
    const core::MeshQuality q = core::evaluate_mesh(mesh_of(got->triangles));  // before the manifold split
    EXPECT_EQ(q.boundary_edges, 0u);
    EXPECT_EQ(q.inconsistent_edges, 0u);
  }
}

TEST(BoundedStream, FaceScaffoldingStaysOutOfTheOutputAndOffTheSurface) {
  // The face scaffolding goes in only where half the scaffolding margin is a number of sample
  // spacings (here the least allowed, kFaceSafeSpacings; by default more, where it pays) and the
  // box is 4 grid spacings wide across the sweep (kFaceLeastCells): a capsule 10 long and 0.5
  // wide, densely sampled (8.8 spacings), in a scanner's box reaching 5 beyond its ends and 0.5
  // beyond its sides. Measured: 1,040 face points, peak 31,936 vertices against 56,016
  // without, lag max 13 both, 0 of 239,996 triangles differing from in-core either way.
  const auto points = sorted_along(random_on_capsule(120000, 25, 10.0, 0.25), Axis::x);
  const auto slices = equal_slices(points.size(), 30);
  streaming::StreamOptions o = defaults_along_x(points);
  o.bounds = {{-5.25, -0.75, -0.75}, {15.25, 0.75, 0.75}};
  const PatchChecker without = stream(points, slices, o);  // the default: too few spacings
  o.face_least_spacings = streaming::kFaceSafeSpacings;
  const PatchChecker with = stream(points, slices, o);
  EXPECT_GT(with.stats.face_scaffold_inserted, 0u);
  EXPECT_EQ(without.stats.face_scaffold_inserted, 0u);
  EXPECT_LE(with.stats.peak_vertices, without.stats.peak_vertices);
  for (const auto& [id, position] : with.announced) ASSERT_LT(id, points.size());
  const std::multiset<Triangle> expected = in_core(points, core::SurfaceMode::surface, core::kDefaultPocketRatio);
  EXPECT_LE(differing(with.triangles, expected), expected.size() / 1000);
  expect_closed_manifold(with, 2);
}

TEST(BoundedStream, ADentNextToTheHorizonWaitsInThinSlices) {
  // A dense scan in thin slices (about 170 of 300 points): the horizon is its depth, 2% of the
  // diagonal (the default until the fifteenth session), a few slices. The feet's dents next to
  // it are regions of a few final cells that only a chain from in front of the horizon links to
  // the front, and the in-core sweep enters them only from far ahead (6 to 68 slices later on a
  // 200k scan). Sealed by force, as the inside of a closed object is, they were written and made
  // handles (measured on this input: 432 triangles differing from in-core, Euler -4 instead of
  // 2); small regions now wait. Measured since: 0 differing with the density rule on the smallest
  // rho of a facet's vertices, 40 (of 100k) on the largest (twenty-second session), 0 again with
  // the dent bound four times larger (twenty-third), 4 with the refinement's third point (its
  // scaffolding differs, twenty-fourth; forced decisions may change 0.1%, this input stays under
  // 0.01%).
  // (The engine's triangles come before the manifold split: in-core has 2 non-manifold edges.)
  const auto points = scan_along_x("triceratops.off", 50000, 5);
  const std::multiset<Triangle> expected = in_core(points, core::SurfaceMode::surface, core::kDefaultPocketRatio);
  streaming::StreamOptions o = defaults_along_x(points);
  o.horizon_depth = 0.02;
  const PatchChecker got = stream(points, equal_slices(points.size(), points.size() / 300), o);
  EXPECT_GT(got.stats.forced_seals, 0u);
  EXPECT_LT(got.stats.peak_vertices, points.size() / 3);
  EXPECT_LE(differing(got.triangles, expected), expected.size() / 10000);
  const core::MeshQuality q = core::evaluate_mesh(mesh_of(got.triangles));
  EXPECT_EQ(q.boundary_edges, 0u);
  EXPECT_EQ(q.inconsistent_edges, 0u);
  EXPECT_EQ(q.euler_characteristic, 2);
}

TEST(BoundedStream, NoScaffoldingBehindAFacetTheFrontOpens) {
  // Samples of the unit sphere are cospherical up to rounding: every cell of four samples has
  // the sphere as its circumsphere, so a refinement point at the center is in conflict with the
  // whole inside. The front opens some facets of samples next to that star (a sliver's facet,
  // whose fourth point lies in its half-ball), and through the point's facets, which always
  // open, it swept the whole inside: the surface came out inside out, with a hole (this seed of
  // the scan simulator's sphere, 3,000-point slices: volume -4.187, 4 boundary edges). Such a
  // point is refused now.
  tools::SampleOptions sampling;
  sampling.points = 30000;
  sampling.seed = 2;
  const auto points = sorted_along(tools::sample_shape("sphere", sampling), Axis::x);
  const std::multiset<Triangle> expected = in_core(points, core::SurfaceMode::surface, core::kDefaultPocketRatio);
  const PatchChecker got = stream(points, equal_slices(points.size(), 10), defaults_along_x(points));
  EXPECT_GT(got.stats.scaffold_inserted, 0u);
  EXPECT_EQ(differing(got.triangles, expected), 0u);
  expect_closed_manifold(got, 2);
  EXPECT_NEAR(core::evaluate_mesh(mesh_of(got.triangles)).signed_volume, 4 * M_PI / 3, 0.01);
}

TEST(BoundedStream, TheInsideIsNotHeldThroughTheHorizonsDensityTests) {
  // A shallow horizon (1% of the diagonal, 80 slices of 1,250 points): the cells beyond it
  // straddle it, and their facets' density tests wait for a rho near the bound. Counted as
  // possibly open, they linked the waiting front outside to the model's inside, which then waited
  // (peak 18,170 vertices on this input; 26,037 before refinement points behind an opening facet
  // were refused). Taken as the cells and rho stand, the inside is sealed as it goes (15,931).
  // Triangles differing from in-core: 0 with the density rule on the smallest rho of a facet's
  // vertices; 294 of 200k on the largest (twenty-second session: a pocket by the nose horn of
  // about 100 cells, sealed by force as an inside, gave two handles); 0 with the dent bound four
  // times larger (twenty-third session; peak 15,038).
  const auto points = triceratops_scan(100000);
  const std::multiset<Triangle> expected = in_core(points, core::SurfaceMode::surface, core::kDefaultPocketRatio);
  streaming::StreamOptions o = defaults_along_x(points);
  o.horizon_depth = 0.01;
  const PatchChecker got = stream(points, equal_slices(points.size(), 80), o);
  EXPECT_LT(got.stats.peak_vertices, 17000u) << got.stats.peak_vertices;
  EXPECT_EQ(differing(got.triangles, expected), 0u);
  const core::MeshQuality q = core::evaluate_mesh(mesh_of(got.triangles));  // before the manifold split
  EXPECT_EQ(q.boundary_edges, 0u);
  EXPECT_EQ(q.inconsistent_edges, 0u);
  EXPECT_EQ(q.euler_characteristic, 2);
}

TEST(BoundedStream, TheSameStreamMakesTheSameDecisionsWhereverItsMemoryLies) {
  // The forced decisions follow the order CGAL makes cells in, which its vertex removal took
  // from the vertices' addresses (a map of handles) until vertices carried creation stamps
  // (core/delaunay.hpp): the same stream then gave run-dependent counts and peaks (100k
  // triceratops in 500-point slices: 4,168,331 to 4,180,110 forced decisions; 16M: 0.5 to 1.4 GB).
  // The second stream here runs with the heap laid out otherwise.
  const auto points = triceratops_scan(20000);
  const streaming::StreamOptions o = defaults_along_x(points);
  const PatchChecker first = stream(points, equal_slices(points.size(), 100), o);
  // Holes of many sizes all over the heap: the cells' blocks land in them in no order.
  std::vector<std::vector<char>> elsewhere;
  for (std::size_t k = 0; k < 4000; ++k) elsewhere.emplace_back(1024 + (k * 7919) % 120000);
  for (std::size_t k = 0; k < elsewhere.size(); k += 2) elsewhere[k] = {};
  const PatchChecker second = stream(points, equal_slices(points.size(), 100), o);
  ASSERT_GT(first.stats.forced_decisions, 0u);
  EXPECT_EQ(second.stats.forced_decisions, first.stats.forced_decisions);
  EXPECT_EQ(second.stats.forced_seals, first.stats.forced_seals);
  EXPECT_EQ(second.stats.resealed, first.stats.resealed);
  EXPECT_EQ(second.stats.scaffold_inserted, first.stats.scaffold_inserted);
  EXPECT_EQ(second.stats.peak_vertices, first.stats.peak_vertices);
  EXPECT_EQ(second.lags, first.lags);
  EXPECT_TRUE(second.triangles == first.triangles);
}

class BoundedStreamOnDataset : public ::testing::TestWithParam<std::tuple<const char*, double>> {};

TEST_P(BoundedStreamOnDataset, ClosedOrientedAndNearInCore) {
  // The raw datasets are sparse (2k to 12k points) and 30 slices make the horizon short next to
  // their features: forced decisions change a few percent of the triangles (measured 0% to 6.4%;
  // dense scans of the same models 0% at the default ratio, see README "Bounded regime"), never
  // the closedness or the orientation.
  const auto [name, ratio] = GetParam();
  const auto points = sorted_along(dataset(name), Axis::x);
  const std::multiset<Triangle> expected = in_core(points, core::SurfaceMode::surface, ratio);
  const PatchChecker got =
      stream(points, equal_slices(points.size(), 30), Axis::x, core::SurfaceMode::surface, ratio, true, 2);
  const core::MeshQuality q = core::evaluate_mesh(mesh_of(got.triangles));
  EXPECT_EQ(q.boundary_edges, 0u);
  EXPECT_EQ(q.inconsistent_edges, 0u);
  EXPECT_LE(differing(got.triangles, expected), expected.size() / 10) << differing(got.triangles, expected) << " of "
                                                                      << expected.size();
  for (const auto& [id, position] : got.announced) ASSERT_LT(id, points.size());
  // Forced decisions happened, and bubbles were still found and dropped beside them. Forced
  // sealing too on the shark and the kitten; on knot2 at A = 5 and the triceratops at A = 0 every
  // region that only the horizon's cells could open is within the dent bound in these slices, and
  // waits (twenty-third session: triceratops 352 triangles differing at A = 0, from scaffolding,
  // against 416 with 560 cells sealed by force under the smaller bound, 0 at A = 5; knot2 0 at
  // A = 0, 20 at A = 5).
  EXPECT_GT(got.stats.forced_decisions, 0u);
  if (std::string(name) != "triceratops.off" && std::string(name) != "knot2.off") {
    EXPECT_GT(got.stats.forced_seals, 0u);
  }
  EXPECT_GT(got.stats.bubble_triangles, 0u);
  // Vertices left while the stream went on, the density rule's large regions (which reach the
  // newest slice) included: measured 31% to 70% of the points held at the peak; the shark at the
  // default ratio held them all before the cells settled behind the horizon were sealed by force.
  EXPECT_LT(got.stats.peak_vertices, points.size() * 95 / 100);
}

INSTANTIATE_TEST_SUITE_P(Shared, BoundedStreamOnDataset,
                         ::testing::Combine(::testing::Values("triceratops.off", "knot2.off", "mech-holes-shark.off",
                                                              "kitten.xyz"),
                                            ::testing::Values(0.0, core::kDefaultPocketRatio)));

}  // namespace
}  // namespace convect::test
