// The exact streaming regime: for every slicing, the union of the patches equals the in-core
// reconstruction triangle for triangle; patches never repeat a triangle, announce every vertex
// before or with its first use, and never use a retired vertex again.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <random>
#include <set>

#include "../core/engine/test_points.hpp"
#include "convect/core/reconstruct.hpp"
#include "convect/streaming/stream_engine.hpp"

namespace convect::test {
namespace {

using streaming::Axis;
using Triangle = std::array<std::array<double, 3>, 3>;

Triangle canonical(Triangle t) {
  std::rotate(t.begin(), std::min_element(t.begin(), t.end()), t.end());
  return t;
}

std::multiset<Triangle> in_core(const std::vector<Vec3>& points, core::SurfaceMode mode, double ratio) {
  core::ReconstructionOptions o;
  o.mode = mode;
  o.pocket_ratio = ratio;
  const core::Reconstruction r = core::reconstruct(points, o);
  std::multiset<Triangle> out;
  for (const auto& t : r.mesh.triangles) {
    Triangle c;
    for (int k = 0; k < 3; ++k) c[k] = {r.mesh.vertices[t[k]].x, r.mesh.vertices[t[k]].y, r.mesh.vertices[t[k]].z};
    out.insert(canonical(c));
  }
  return out;
}

double coord(const Vec3& p, Axis a) { return a == Axis::x ? p.x : a == Axis::y ? p.y : p.z; }

streaming::Box bounding_box(const std::vector<Vec3>& points) {
  streaming::Box b{points[0], points[0]};
  for (const Vec3& p : points) {
    b.min = {std::min(b.min.x, p.x), std::min(b.min.y, p.y), std::min(b.min.z, p.z)};
    b.max = {std::max(b.max.x, p.x), std::max(b.max.y, p.y), std::max(b.max.z, p.z)};
  }
  return b;
}

/// Collects patches and checks the stream invariants as they arrive.
struct PatchChecker {
  std::map<std::uint64_t, Vec3> announced;
  std::set<std::uint64_t> retired;
  std::multiset<Triangle> triangles;
  std::size_t before_finish = 0;
  streaming::StreamStats last_slice, stats;  // after the last slice, after finish()

  void take(const streaming::Patch& p) {
    for (const auto& v : p.new_vertices) {
      EXPECT_TRUE(announced.emplace(v.id, v.position).second) << "vertex " << v.id << " announced twice";
    }
    for (const auto& t : p.triangles) {
      Triangle c;
      for (int k = 0; k < 3; ++k) {
        auto it = announced.find(t[k]);
        ASSERT_NE(it, announced.end()) << "triangle uses unannounced vertex " << t[k];
        EXPECT_EQ(retired.count(t[k]), 0u) << "triangle uses retired vertex " << t[k];
        c[k] = {it->second.x, it->second.y, it->second.z};
      }
      const Triangle key = canonical(c);
      EXPECT_EQ(triangles.count(key), 0u) << "triangle emitted twice";
      triangles.insert(key);
    }
    for (std::uint64_t id : p.retired) {
      EXPECT_TRUE(announced.count(id)) << "retired vertex " << id << " was never announced";
      EXPECT_TRUE(retired.insert(id).second) << "vertex " << id << " retired twice";
    }
  }
};

/// `points` in the order a scanner sweeping along `axis` delivers them.
std::vector<Vec3> sorted_along(std::vector<Vec3> points, Axis axis) {
  std::stable_sort(points.begin(), points.end(),
                   [axis](const Vec3& a, const Vec3& b) { return coord(a, axis) < coord(b, axis); });
  return points;
}

/// Streams `points` (sorted along `axis`) in slices of the given sizes (zero: an empty slice).
PatchChecker stream(const std::vector<Vec3>& points, const std::vector<std::size_t>& sizes, Axis axis,
                    core::SurfaceMode mode, double ratio, bool evict = true) {
  streaming::StreamOptions o;
  o.evict = evict;
  o.bounds = bounding_box(points);
  o.axis = axis;
  o.mode = mode;
  o.pocket_ratio = ratio;
  streaming::StreamEngine engine(o);
  PatchChecker checker;
  std::size_t at = 0;
  double bound = coord(points[0], axis);
  for (std::size_t size : sizes) {
    const std::size_t end = std::min(points.size(), at + size);
    std::vector<Vec3> slice(points.begin() + at, points.begin() + end);
    at = end;
    if (at < points.size()) bound = coord(points[at], axis);
    checker.take(engine.add_slice(slice, bound));
  }
  EXPECT_EQ(at, points.size()) << "slicing does not cover the input";
  checker.before_finish = checker.triangles.size();
  checker.last_slice = engine.stats();
  checker.take(engine.finish());
  EXPECT_EQ(checker.retired.size(), checker.announced.size()) << "finish leaves vertices unretired";
  checker.stats = engine.stats();
  EXPECT_EQ(checker.stats.triangles, checker.triangles.size());
  return checker;
}

std::vector<std::size_t> equal_slices(std::size_t n, std::size_t count) {
  std::vector<std::size_t> s(count, (n + count - 1) / count);
  return s;
}

std::vector<std::size_t> random_slices(std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<std::size_t> size(0, std::max<std::size_t>(2, n / 20));
  std::vector<std::size_t> s;
  for (std::size_t total = 0; total < n;) {
    s.push_back(rng() % 4 == 0 ? 0 : size(rng));  // one slice in four is empty
    total += s.back();
  }
  return s;
}

void expect_equals_in_core(const std::vector<Vec3>& input, core::SurfaceMode mode, double ratio, Axis axis = Axis::z) {
  // Ids are stream positions and decide the orientation of thin facets: compare with the in-core
  // run on the points in stream order.
  const std::vector<Vec3> points = sorted_along(input, axis);
  const std::multiset<Triangle> expected = in_core(points, mode, ratio);
  const std::vector<std::vector<std::size_t>> slicings = {
      {points.size()}, equal_slices(points.size(), 10), random_slices(points.size(), 1), random_slices(points.size(), 2)};
  for (const auto& sizes : slicings) {
    const PatchChecker got = stream(points, sizes, axis, mode, ratio);
    EXPECT_EQ(got.triangles.size(), expected.size()) << sizes.size() << " slices";
    EXPECT_TRUE(got.triangles == expected) << sizes.size() << " slices: streamed differs from in-core";
  }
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

TEST(ExactStream, DensityRuleKeepsEveryVertex) {
  // A freed vertex could still be among the k nearest neighbours of a vertex whose rho is not
  // final: with the density rule on, nothing is evicted.
  const auto points = sorted_along(random_patch(1500, 8, 0.01), Axis::x);
  const PatchChecker got = stream(points, equal_slices(points.size(), 20), Axis::x, core::SurfaceMode::raw, 2.0);
  EXPECT_EQ(got.stats.evicted_vertices, 0u);
  EXPECT_EQ(got.stats.peak_vertices, points.size() - got.stats.duplicates_merged);
}

}  // namespace
}  // namespace convect::test
