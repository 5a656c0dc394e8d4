#include "convect/core/reconstruct.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <deque>
#include <functional>
#include <future>
#include <limits>
#include <mutex>
#include <numeric>
#include <string>

#include "convect/core/convection.hpp"
#include "convect/core/delaunay_insertion.hpp"
#include "convect/core/error.hpp"
#include "convect/core/local_density.hpp"
#include "convect/core/manifold_split.hpp"
#include "convect/core/nested_passes.hpp"
#include "convect/core/delaunay_noise.hpp"
#include "convect/core/sheet_decision.hpp"
#include "convect/core/surface_normals.hpp"
#include "convect/core/surface_smoothing.hpp"
#include "convect/core/thin_parts.hpp"
#include "convect/core/tunnel_plugs.hpp"
#include "convect/core/release.hpp"
#include "convect/core/stopwatch.hpp"

namespace convect::core {
namespace {

/// rho already on every vertex (squared_rho_of_points).
class CachedDensity : public DensitySource {
 public:
  std::optional<double> squared_rho(Vertex_handle v) override { return v->info().squared_rho; }
};

/// Throws InvalidInput for point `p` at input position `at` with a non-finite coordinate.
void check_finite(const Vec3& p, std::size_t at) {
  if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
    throw InvalidInput("point " + std::to_string(at) + " has a non-finite coordinate");
}

/// Throws InvalidInput for more points than vertex ids can number.
void check_count(std::size_t count) {
  if (count >= std::numeric_limits<std::uint32_t>::max())
    throw InvalidInput("too many points for one in-core reconstruction: " + std::to_string(count));
}

void check_points(const std::vector<Vec3>& points) {
  check_count(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) check_finite(points[i], i);
}

/// The surface of one SHRINK pass as input ids, in three parts (the rest needs no triangulation).
struct PassSurface {
  std::vector<IdTriangle> surface, thin, bubbles;
};

/// The surface of one SHRINK pass: its thin facets apart, and in the default mode its bubbles'
/// facets apart. `flip` reverses the triangles (a nested cavity's surface).
PassSurface take_surface(const Convection& convection, const ReconstructionOptions& options, bool flip,
                         ReconstructionStats& stats) {
  std::vector<Cell_handle> scratch;
  PassSurface out;
  convection.raw_surface([&](const RawTriangle& t) {
    stats.thin_facets += t.thin;
    const bool bubble = options.mode == SurfaceMode::surface && !t.thin &&
                        in_bubble(t.inside, convection, options.bubble_cells, scratch);
    stats.bubble_triangles += bubble;
    IdTriangle ids{t.vertices[0]->info().id, t.vertices[1]->info().id, t.vertices[2]->info().id};
    if (flip) std::swap(ids[1], ids[2]);
    (t.thin ? out.thin : bubble ? out.bubbles : out.surface).push_back(ids);
  });
  return out;
}

/// Appends a pass's surface: in raw mode its raw result; else without its bubbles (but the sides
/// that fill a kept sheet's holes), with the sheets options.thin_parts says (sheet_decision.hpp),
/// and its tunnel plugs on both sides (options.plug_tunnels).
void append_surface(PassSurface pass, const ReconstructionOptions& options, const std::vector<Vec3>& points,
                    std::vector<IdTriangle>& out, ReconstructionStats& stats) {
  auto& [surface, thin, bubbles] = pass;
  std::vector<IdTriangle> sheets, plugs;
  if (options.mode == SurfaceMode::raw) {
    sheets = std::move(thin);
  } else {
    std::vector<bool> kept(thin.size(), false);
    const bool plugging = options.plug_tunnels && options.thin_parts != ThinParts::convect;
    SurfaceOnEdges on_thin_edges;
    if (options.thin_parts != ThinParts::drop || plugging) {
      // The edges of the bubbles too: a side that fills a hole may bound a hole in turn.
      std::vector<IdTriangle> facets(thin);
      facets.insert(facets.end(), bubbles.begin(), bubbles.end());
      on_thin_edges = surface_on_edges(facets, surface);
    }
    if (options.thin_parts != ThinParts::drop) {
      SheetDecision d = decide_sheets(
          thin, bubbles, [&](std::uint32_t a, std::uint32_t b) { return on_thin_edges.at(a, b); },
          [&](std::uint32_t id) { return points[id]; }, min_sheet_triangles(options.thin_parts), options.fill_holes);
      kept = std::move(d.kept);
      stats.thin_kept += static_cast<std::uint64_t>(std::count(kept.begin(), kept.end(), true));
      stats.sheet_fins += d.fins;
      stats.rim_samples += d.rim_samples;
      stats.bubble_sides += d.sides.size();
      stats.hole_fillers += d.fillers.size();
      sheets = std::move(d.sheets);
    }
    if (plugging) {
      for (std::uint32_t i : tunnel_plugs(thin, kept, surface, on_thin_edges)) {
        plugs.push_back(thin[i]);
        plugs.push_back({thin[i][0], thin[i][2], thin[i][1]});
        ++stats.tunnel_plugs;
      }
    }
  }
  if (out.empty()) {
    out = std::move(surface);
  } else {
    out.insert(out.end(), surface.begin(), surface.end());
  }
  out.insert(out.end(), plugs.begin(), plugs.end());
  out.insert(out.end(), sheets.begin(), sheets.end());
}

/// The triangulation's vertices (each point once), for smooth_onto_samples().
std::vector<KNearest::Coords> vertex_samples(const Delaunay& dt) {
  std::vector<KNearest::Coords> samples;
  samples.reserve(dt.number_of_vertices());
  for (auto v = dt.finite_vertices_begin(); v != dt.finite_vertices_end(); ++v)
    samples.push_back({v->point().x(), v->point().y(), v->point().z()});
  return samples;
}

/// The smoothing (surface_smoothing.hpp) of the surface `triangles` (input ids into
/// `positions`), each vertex onto the plane of its k nearest `samples` within `radius`.
SmoothingCounts smooth_onto_samples(std::vector<KNearest::Coords> samples, const std::vector<IdTriangle>& triangles,
                                    int k, double radius, std::vector<Vec3>& positions) {
  const KNearest tree(std::move(samples));
  auto target = [&](std::uint32_t id) {
    const Vec3& p = positions[id];
    return plane_fit_projection(p, nearest_within({&tree}, p, k, radius));
  };
  return smooth_vertices(triangles, target, positions);
}

/// Batches handed from the feed's thread to the triangulating one, at most kHeld at once.
class BatchQueue {
 public:
  struct Batch {
    std::vector<Vec3> points;
    std::vector<std::uint32_t> positions;
  };
  /// False once the queue is closed (the taker stopped).
  bool put(Batch batch) {
    std::unique_lock<std::mutex> lock(mutex_);
    room_.wait(lock, [&] { return closed_ || batches_.size() < kHeld; });
    if (closed_) return false;
    batches_.push_back(std::move(batch));
    ready_.notify_one();
    return true;
  }
  /// False once the queue is closed and empty.
  bool take(Batch& batch) {
    std::unique_lock<std::mutex> lock(mutex_);
    ready_.wait(lock, [&] { return closed_ || !batches_.empty(); });
    if (batches_.empty()) return false;
    batch = std::move(batches_.front());
    batches_.pop_front();
    room_.notify_one();
    return true;
  }
  void close() {
    std::lock_guard<std::mutex> lock(mutex_);
    closed_ = true;
    ready_.notify_all();
    room_.notify_all();
  }
  /// Closes the queue when it goes out of scope, however that happens (the other side then
  /// stops instead of waiting forever).
  struct Closer {
    BatchQueue& queue;
    ~Closer() { queue.close(); }
  };

 private:
  static constexpr std::size_t kHeld = 4;
  std::mutex mutex_;
  std::condition_variable ready_, room_;
  std::deque<Batch> batches_;
  bool closed_ = false;
};

/// The points of a feed by input position, numbered in that order: what reconstruct(points)
/// would take, and each position's number.
struct FedPoints {
  std::vector<Vec3> points;
  std::vector<std::uint32_t> number_of;  // by input position
  std::vector<double> squared_rho;       // by number, when asked
};

/// Runs `feed` (`expected` points) into `queue` (closed at the end, or on an error, which is
/// rethrown), checking each point as check_points does; then numbers the points and finds their
/// rho (k > 0).
FedPoints run_feed(PointFeed& feed, std::uint64_t expected, BatchQueue& queue, int k) {
  const BatchQueue::Closer closer{queue};
  // The points by input position, then moved down in place to their numbers.
  std::vector<Vec3> points;
  std::vector<bool> given;
  points.reserve(expected);
  given.reserve(expected);
  std::size_t count = 0;
  BatchQueue::Batch batch;
  while (feed.next(batch.points, batch.positions)) {
    if (batch.positions.size() != batch.points.size())
      throw InvalidInput("a point feed gave " + std::to_string(batch.points.size()) + " points with " +
                         std::to_string(batch.positions.size()) + " positions");
    for (std::size_t i = 0; i < batch.points.size(); ++i) {
      const std::uint32_t at = batch.positions[i];
      check_finite(batch.points[i], at);
      if (at >= points.size()) {
        points.resize(at + std::size_t{1});
        given.resize(at + std::size_t{1}, false);
      }
      if (given[at]) throw InvalidInput("a point feed gave input position " + std::to_string(at) + " twice");
      given[at] = true;
      points[at] = batch.points[i];
    }
    count += batch.points.size();
    check_count(count);
    if (!queue.put(std::move(batch))) return {};  // the triangulation stopped
  }
  queue.close();
  FedPoints fed;
  fed.number_of.assign(points.size(), 0);
  std::uint32_t n = 0;
  for (std::size_t at = 0; at < points.size(); ++at) {
    if (!given[at]) continue;
    fed.number_of[at] = n;
    points[n++] = points[at];
  }
  points.resize(n);
  fed.points = std::move(points);
  if (k > 0) fed.squared_rho = squared_rho_of_points(fed.points, k);
  return fed;
}

/// The points' rho^2 by index, when the density rule needs it (waiting for it if need be).
using RhoSource = std::function<std::vector<double>()>;

/// reconstruct() once `dt` holds the points (their ids their indices in `points`); `rho` is
/// called for their rho when the density rule is on; `t0` is when the triangulation began, of
/// which it waited result.stats.feed_wait_seconds for points. Clears `dt` once the surface is
/// taken from it.
Reconstruction reconstruct_triangulated(Delaunay& dt, const std::vector<Vec3>& points, const RhoSource& rho,
                                        const ReconstructionOptions& options, Reconstruction result,
                                        Clock::time_point t0);

}  // namespace

Reconstruction reconstruct(const std::vector<Vec3>& points, const ReconstructionOptions& options) {
  check_points(points);
  Reconstruction result;
  result.stats.input_points = points.size();
  auto t0 = Clock::now();
  // The density rule's rho needs the points alone: computed on another thread meanwhile.
  std::future<std::vector<double>> rho;
  if (options.pocket_ratio > 0)
    rho = std::async(std::launch::async, squared_rho_of_points, std::cref(points), options.pocket_k);
  Delaunay dt;
  result.stats.duplicates_merged = insert_points(dt, points, nullptr, 0, nullptr, options.progress);
  return reconstruct_triangulated(dt, points, [&] { return rho.get(); }, options, std::move(result), t0);
}

Reconstruction reconstruct(PointFeed& feed, const ReconstructionOptions& options) {
  Reconstruction result;
  const auto t0 = Clock::now();
  BatchQueue queue;
  const std::uint64_t expected = feed.expected_points();  // read here, before the feed's thread runs
  std::future<FedPoints> fed_future = std::async(std::launch::async, run_feed, std::ref(feed), expected, std::ref(queue),
                                                 options.pocket_ratio > 0 ? options.pocket_k : 0);
  Delaunay dt;
  {
    const BatchQueue::Closer closer{queue};  // the feed's thread stops if the triangulation throws
    // The vertices' ids are input positions until the feed ends, then numbers.
    BatchQueue::Batch batch;
    std::uint64_t inserted = 0;
    for (;;) {
      const auto asked = Clock::now();
      const bool more = queue.take(batch);
      result.stats.feed_wait_seconds += seconds_since(asked);
      if (!more) break;
      result.stats.duplicates_merged += insert_points(dt, batch.points, &batch.positions, 0, nullptr, {});
      inserted += batch.points.size();
      if (options.progress) options.progress({"delaunay", inserted, std::max(inserted, expected)});
    }
  }
  const auto asked = Clock::now();
  FedPoints fed = fed_future.get();  // its rho may still be on the way
  result.stats.feed_wait_seconds += seconds_since(asked);
  for (auto v = dt.finite_vertices_begin(); v != dt.finite_vertices_end(); ++v) v->info().id = fed.number_of[v->info().id];
  release(fed.number_of);
  result.stats.input_points = fed.points.size();
  return reconstruct_triangulated(dt, fed.points, [&] { return std::move(fed.squared_rho); }, options,
                                  std::move(result), t0);
}

namespace {

Reconstruction reconstruct_triangulated(Delaunay& dt, const std::vector<Vec3>& points, const RhoSource& rho,
                                        const ReconstructionOptions& options, Reconstruction result,
                                        Clock::time_point t0) {
  ReconstructionStats& stats = result.stats;
  stats.vertices = dt.number_of_vertices();
  require_dimension_3(dt);
  stats.noise = estimate_noise(dt);
  stats.finite_cells = dt.number_of_finite_cells();
  stats.delaunay_seconds = seconds_since(t0) - stats.feed_wait_seconds;

  t0 = Clock::now();
  const bool nesting = options.mode == SurfaceMode::surface && options.nested;
  const bool smoothing = options.mode == SurfaceMode::surface && options.smoothing_neighbours > 0;
  PassSurface first;
  std::vector<std::pair<Point, VertexInfo>> rest;  // nesting: what the first pass left unreached
  std::vector<KNearest::Coords> samples;           // smoothing: the points, each once
  {
    CachedDensity cached;
    const bool density_rule = options.pocket_ratio > 0;
    if (density_rule) {
      const std::vector<double> squared_rho = rho();
      for (auto v = dt.finite_vertices_begin(); v != dt.finite_vertices_end(); ++v)
        v->info().squared_rho = squared_rho[v->info().id];
    }
    Convection convection(dt, {options.pocket_ratio, options.pocket_k}, Convection::Regime::in_core,
                          density_rule ? &cached : nullptr);
    convection.shrink(nullptr, options.progress);
    stats.swept_cells = convection.counts().swept_cells;
    stats.collapses = convection.counts().collapses;
    stats.convection_seconds = seconds_since(t0);

    t0 = Clock::now();
    first = take_surface(convection, options, false, stats);
    if (nesting) rest = nested_points(dt, convection, options.pocket_k);
    if (smoothing) samples = vertex_samples(dt);
  }
  // The steps below need the triangulation no more, and take their arrays from its memory (the
  // in-core CLI keeps freed memory in the heap). 1M triceratops scan: the split 0.69 -> 0.39 s,
  // peak RSS 862 -> 656 MB. 1M shark scan, nearly all of it a sheet: extraction 4.2 -> 3.7 s, peak
  // RSS 1,016 -> 833 MB.
  dt.clear();
  std::vector<IdTriangle> triangles;
  append_surface(std::move(first), options, points, triangles, stats);
  // Nested components: SHRINK again on what the previous pass left unreached (nested_passes.hpp).
  while (rest.size() >= 4 && stats.nested_passes < kMaxNestedPasses) {
    Delaunay nested;
    nested.insert(rest.begin(), rest.end());
    if (nested.dimension() < 3) break;
    Convection pass(nested, {options.pocket_ratio, options.pocket_k});
    pass.shrink();
    ++stats.nested_passes;
    PassSurface surface = take_surface(pass, options, stats.nested_passes % 2 == 1, stats);
    rest = nested_points(nested, pass, options.pocket_k);
    nested.clear();
    append_surface(std::move(surface), options, points, triangles, stats);
  }
  // The output's positions by input id: the samples', or smoothed (after the split, which tells
  // the sheets at an edge apart by the samples' positions, as the stream does).
  std::vector<Vec3> smoothed;
  if (smoothing) {
    smoothed = points;
    result.smoothing_neighbours = options.smoothing_neighbours;
    const SmoothingCounts counts = smooth_onto_samples(std::move(samples), triangles, options.smoothing_neighbours,
                                                       options.smoothing_radius, smoothed);
    stats.smoothed_vertices = counts.moved;
    stats.smoothing_held = counts.held;
  }
  const std::vector<Vec3>& positions = smoothed.empty() ? points : smoothed;
  // The split changes only the fans of the vertices it copies: the normals of the surface before
  // it are computed meanwhile, on another thread and on the input ids, and those of the copied
  // vertices again after.
  std::future<std::vector<Vec3>> normals_by_id;
  if (options.mode == SurfaceMode::surface)
    normals_by_id = std::async(std::launch::async, [&] { return vertex_normals(positions, triangles); });
  // Output vertices: those used by a kept triangle, in input order.
  std::vector<std::uint32_t> slot(points.size(), std::numeric_limits<std::uint32_t>::max());
  for (const IdTriangle& t : triangles)
    for (std::uint32_t id : t) slot[id] = 0;
  const std::size_t used = static_cast<std::size_t>(std::count(slot.begin(), slot.end(), 0u));
  result.input_index.reserve(used);
  result.mesh.vertices.reserve(used);
  result.mesh.triangles.reserve(triangles.size());
  for (std::uint32_t i = 0; i < slot.size(); ++i) {
    if (slot[i] != 0) continue;
    slot[i] = static_cast<std::uint32_t>(result.input_index.size());
    result.input_index.push_back(i);
    result.mesh.vertices.push_back(points[i]);
  }
  for (const IdTriangle& t : triangles) result.mesh.triangles.push_back({slot[t[0]], slot[t[1]], slot[t[2]]});
  if (options.mode == SurfaceMode::surface) {
    const std::uint32_t unsplit_vertices = static_cast<std::uint32_t>(result.mesh.vertices.size());
    const SplitCounts split = split_non_manifold(result.mesh);
    for (std::uint32_t v : split.copies_of) result.input_index.push_back(result.input_index[v]);
    if (!smoothed.empty())
      for (std::size_t v = 0; v < result.mesh.vertices.size(); ++v) result.mesh.vertices[v] = smoothed[result.input_index[v]];
    stats.split_vertices = split.added_vertices;
    stats.paired_edges = split.paired_edges;
    stats.untangled_edges = split.untangled_edges;
    std::vector<std::uint32_t> changed(split.copies_of);
    for (std::uint32_t k = 0; k < split.copies_of.size(); ++k) changed.push_back(unsplit_vertices + k);
    const std::vector<Vec3> by_id = normals_by_id.get();
    result.mesh.normals.resize(unsplit_vertices);
    for (std::uint32_t v = 0; v < unsplit_vertices; ++v) result.mesh.normals[v] = by_id[result.input_index[v]];
    update_vertex_normals(result.mesh, changed, result.mesh.normals);
  }
  stats.triangles = result.mesh.triangles.size();
  stats.extraction_seconds = seconds_since(t0);
  return result;
}

}  // namespace

}  // namespace convect::core
