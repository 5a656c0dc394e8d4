#pragma once
// Streaming a point set through the engine in tests: slicings, and a collector that checks the
// patch invariants as patches arrive (never a triangle twice, every vertex announced before or
// with its first use, never a retired vertex used again).
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <random>
#include <set>

#include "../core/engine/test_points.hpp"
#include "convect/core/mesh_io.hpp"
#include "convect/core/mesh_quality.hpp"
#include "convect/core/reconstruct.hpp"
#include "convect/streaming/stream_engine.hpp"

namespace convect::test {

using streaming::Axis;
using Triangle = std::array<std::array<double, 3>, 3>;

inline Triangle canonical(Triangle t) {
  std::rotate(t.begin(), std::min_element(t.begin(), t.end()), t.end());
  return t;
}

/// The in-core triangles; `bubble_triangles`, when given, receives the count of bubble facets
/// the default surface dropped.
inline std::multiset<Triangle> in_core(const std::vector<Vec3>& points, const core::ReconstructionOptions& o,
                                       std::uint64_t* bubble_triangles = nullptr) {
  const core::Reconstruction r = core::reconstruct(points, o);
  if (bubble_triangles) *bubble_triangles = r.stats.bubble_triangles;
  std::multiset<Triangle> out;
  for (const auto& t : r.mesh.triangles) {
    Triangle c;
    for (int k = 0; k < 3; ++k) c[k] = {r.mesh.vertices[t[k]].x, r.mesh.vertices[t[k]].y, r.mesh.vertices[t[k]].z};
    out.insert(canonical(c));
  }
  return out;
}

inline std::multiset<Triangle> in_core(const std::vector<Vec3>& points, core::SurfaceMode mode, double ratio,
                                       std::uint64_t* bubble_triangles = nullptr,
                                       core::ThinParts thin_parts = core::ThinParts::drop) {
  core::ReconstructionOptions o;
  o.mode = mode;
  o.pocket_ratio = ratio;
  o.thin_parts = thin_parts;
  return in_core(points, o, bubble_triangles);
}

/// The streamed triangles as a mesh, vertices merged by position.
inline core::Mesh mesh_of(const std::multiset<Triangle>& triangles) {
  core::Mesh m;
  std::map<std::array<double, 3>, std::uint32_t> index;
  for (const Triangle& t : triangles) {
    core::Triangle out;
    for (int k = 0; k < 3; ++k) {
      auto [it, added] = index.emplace(t[k], static_cast<std::uint32_t>(m.vertices.size()));
      if (added) m.vertices.push_back({t[k][0], t[k][1], t[k][2]});
      out[k] = it->second;
    }
    m.triangles.push_back(out);
  }
  return m;
}

/// Triangles in one set and not in the other, both ways.
inline std::size_t differing(const std::multiset<Triangle>& a, const std::multiset<Triangle>& b) {
  std::vector<Triangle> d;
  std::set_symmetric_difference(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(d));
  return d.size();
}

inline double coord(const Vec3& p, Axis a) { return a == Axis::x ? p.x : a == Axis::y ? p.y : p.z; }

inline streaming::Box bounding_box(const std::vector<Vec3>& points) {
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
  /// The slice (from 1) that brought each point, by id, when known; then `lags` collects, for
  /// every triangle, the slices from its newest vertex's to its patch's.
  std::vector<std::uint64_t> arrival, lags;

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
      if (!arrival.empty())
        lags.push_back(p.slices - std::max({arrival.at(t[0]), arrival.at(t[1]), arrival.at(t[2])}));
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
inline std::vector<Vec3> sorted_along(std::vector<Vec3> points, Axis axis) {
  std::stable_sort(points.begin(), points.end(),
                   [axis](const Vec3& a, const Vec3& b) { return coord(a, axis) < coord(b, axis); });
  return points;
}

/// `count` area-weighted samples of the shared mesh `name` (core::sample_surface), moved by
/// Gaussian noise of deviation `noise` times their bounding-box diagonal, as a scanner sweeping
/// along x delivers them.
inline std::vector<Vec3> scan_along_x(const std::string& name, std::size_t count, std::uint64_t seed,
                                      double noise = 0) {
  const core::Mesh model = core::read_mesh(std::string(CONVECT_DATASETS_DIR) + "/" + name);
  std::vector<Vec3> points = core::sample_surface(model, count, seed);
  if (noise > 0) {
    Vec3 lo = points[0], hi = points[0];
    for (const Vec3& p : points) {
      lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
      hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
    }
    std::mt19937_64 random(seed);
    std::normal_distribution<double> offset(0, noise * norm(sub(hi, lo)));
    for (Vec3& p : points) p = {p.x + offset(random), p.y + offset(random), p.z + offset(random)};
  }
  return sorted_along(points, Axis::x);
}

/// Streams `points` (sorted along o.axis, inside o.bounds) in slices of the given sizes (zero: an
/// empty slice).
inline PatchChecker stream(const std::vector<Vec3>& points, const std::vector<std::size_t>& sizes,
                           const streaming::StreamOptions& o) {
  const Axis axis = o.axis;
  streaming::StreamEngine engine(o);
  PatchChecker checker;
  std::size_t at = 0;
  double bound = coord(points[0], axis);
  for (std::size_t size : sizes) {
    const std::size_t end = std::min(points.size(), at + size);
    std::vector<Vec3> slice(points.begin() + at, points.begin() + end);
    checker.arrival.resize(end);
    std::fill(checker.arrival.begin() + at, checker.arrival.end(), engine.stats().slices + 1);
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
  // The emission lag, by its definition: the median and the largest over the triangles.
  std::sort(checker.lags.begin(), checker.lags.end());
  if (!checker.lags.empty()) {
    EXPECT_EQ(checker.stats.lag_median, checker.lags[(checker.lags.size() - 1) / 2]);
    EXPECT_EQ(checker.stats.lag_max, checker.lags.back());
  }
  return checker;
}

/// As above, in the exact regime unless max_lag > 0, in the points' bounding box.
inline PatchChecker stream(const std::vector<Vec3>& points, const std::vector<std::size_t>& sizes, Axis axis,
                           core::SurfaceMode mode, double ratio, bool evict = true, unsigned max_lag = 0,
                           core::ThinParts thin_parts = core::ThinParts::drop, bool refine = true) {
  streaming::StreamOptions o;
  o.refine = refine;
  o.thin_parts = thin_parts;
  o.evict = evict;
  o.max_lag = max_lag;
  o.bounds = bounding_box(points);
  o.axis = axis;
  o.mode = mode;
  o.pocket_ratio = ratio;
  return stream(points, sizes, o);
}

inline std::vector<std::size_t> equal_slices(std::size_t n, std::size_t count) {
  std::vector<std::size_t> s(count, (n + count - 1) / count);
  return s;
}

inline std::vector<std::size_t> random_slices(std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<std::size_t> size(0, std::max<std::size_t>(2, n / 20));
  std::vector<std::size_t> s;
  for (std::size_t total = 0; total < n;) {
    s.push_back(rng() % 4 == 0 ? 0 : size(rng));  // one slice in four is empty
    total += s.back();
  }
  return s;
}

}  // namespace convect::test
