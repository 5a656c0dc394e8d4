#include "convect/streaming/stream_engine.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <deque>
#include <functional>
#include <limits>
#include <numeric>
#include <sstream>
#include <stdexcept>
#include <unordered_map>

#include "convect/core/bubbles.hpp"
#include "convect/core/convection.hpp"
#include "convect/core/delaunay_insertion.hpp"
#include "convect/core/delaunay_noise.hpp"
#include "convect/core/thin_parts.hpp"
#include "cell_archive.hpp"
#include "finality_queue.hpp"
#include "future_region.hpp"
#include "heap_memory.hpp"
#include "held_sheets.hpp"
#include "hole_refill.hpp"
#include "nested_candidates.hpp"
#include "scaffolding.hpp"
#include "streaming_density.hpp"
#include "convect/core/release.hpp"
#include "convect/core/stopwatch.hpp"

namespace convect::streaming {
namespace {

/// Samples the noise estimate waits for (StreamStats::noise).
constexpr std::size_t kNoiseSamples = 20000;

using core::Cell_handle;
using core::Convection;
using core::Vertex_handle;

// Cell bits left to the streaming engine (see core/delaunay.hpp).
constexpr std::uint16_t kSealed = Convection::kSealed;
constexpr std::uint16_t kMark = 1u << 11;        // scratch: reachable in the sealing search
constexpr std::uint16_t kHorizonMark = 1u << 13; // scratch: reachable only from beyond the horizon
constexpr std::uint16_t kRefused = 1u << 15;     // refinement refused its points: not tried again

// Vertex flags.
constexpr std::uint8_t kAnnounced = 1;  // sent in some patch's new_vertices
constexpr std::uint8_t kRetired = 2;    // no later triangle uses it
constexpr std::uint8_t kQueued = 4;     // listed in `recheck`
constexpr std::uint8_t kEvicting = 8;   // listed in `to_evict`
constexpr std::uint8_t kCorner = 16;    // a scaffolding corner of the box: stays to the end
constexpr std::uint8_t kRemoving = 32;  // scratch: scaffolding removed together (remove_scaffold_above)
constexpr std::uint8_t kNestedWait = 64;  // retired unreached, waiting in `nested_candidates` (kept from eviction)
constexpr std::uint8_t kFace = 128;     // face scaffolding (face_points): stays until evicted


std::string describe(const core::Vec3& p) {
  std::ostringstream s;
  s.precision(17);
  s << "(" << p.x << ", " << p.y << ", " << p.z << ")";
  return s.str();
}

using core::timed;

bool finite(const core::Vec3& p) { return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z); }

}  // namespace

/// The state of one stream. Invariants between calls: every swept cell is final; every cell that
/// is not final is in `waiting` (with stale entries of destroyed cells); `unsealed` holds the
/// final, finite, unswept cells
/// not yet known never to be swept. A vertex is checked for retirement when it settles (all its
/// cells final) and again whenever a decision around it changes (`recheck`).
struct StreamEngine::State final : core::ConvectionObserver, core::HoleObserver {
  explicit State(const StreamOptions& o)
      : options(o),
        future(o.bounds, o.axis),
        density(dt, o.pocket_k, future, o.axis),
        waiting(coordinate(o.bounds.min, o.axis), coordinate(o.bounds.max, o.axis)),
        nested_candidates(dt, o.pocket_k, future),
        scaffold_box(scaffolding_box(o.bounds)) {}

  void validate(const std::vector<core::Vec3>& points, double next_lower_bound,
                const std::vector<std::uint32_t>* ids) const;
  /// The bounded regime's insertions (core::HoleObserver): see boundary_facet().
  void boundary_facet(Cell_handle c, int i) override;
  void inserted(Vertex_handle v) override;
  /// The steps after a slice (or at the end).
  void advance();
  /// Marks what became final and runs the convection as far as it can go.
  void sweep_final();
  void start_convection();
  void wait_for_new_cells();
  void refine();
  /// Inserts the face scaffolding (face_points, README "Face scaffolding") between the current
  /// bound and `next_bound`, in the slab the slice just loaded, before the bound rises.
  void insert_face_points(double next_bound);
  /// Whether refinement may insert p, a point for the cell `near` (refine()). `refused_by` is a
  /// cell that refused an earlier point for `near` (or none), tested first, and set to the cell
  /// that refuses p.
  bool acceptable(const core::Point& p, Cell_handle near, double clearance, Cell_handle& refused_by);
  void remove_scaffold_above();
  void wait_for_fresh(Cell_handle seed);
  void wait_for(Cell_handle c);
  void compact_waiting();
  void update_finality();
  void seal();
  /// Seals `cells` (a bubble's: its facets unwritten), writing their facets the swept side rejected.
  void seal_cells(const std::vector<Cell_handle>& cells, bool bubble);
  /// Part of seal(), with its marks still set: see there.
  void seal_inside(double horizon_at, double dent_cells);
  /// Part of seal_inside(): the regions behind the surface, from `seeds`, that nothing can enter
  /// as the cells stand, added to `inside`.
  void seal_behind_surface(double horizon_at, double dent_cells, const std::vector<Cell_handle>& seeds,
                           std::vector<Cell_handle>& inside);
  std::optional<double> horizon() const;
  /// The least depth of the horizon behind the bound (horizon()).
  double horizon_room() const;
  void measure_spacing(const std::vector<Vertex_handle>& fresh);
  bool beyond_horizon(Cell_handle c, const std::optional<double>& horizon_at) const;
  /// Beyond the horizon (finite, not final), not sealed, and not marked by seal()'s searches:
  /// what seal_inside() may seal as it stands.
  bool left_beyond_horizon(Cell_handle c, double horizon_at) const {
    return !(c->info().bits & (kSealed | kMark | kHorizonMark)) && beyond_horizon(c, horizon_at);
  }
  bool has_scaffold(Cell_handle c) const;
  /// True when c has a scaffolding vertex that still stands for space the front may sweep: a
  /// corner or face point of the box, or a refinement point inserted less than max_lag slices ago
  /// (seal()'s forced rule).
  bool has_recent_scaffold(Cell_handle c) const;
  /// The current slice's number as VertexInfo::slice holds it (1 for the first).
  std::uint32_t slice_number() const { return static_cast<std::uint32_t>(std::min<std::uint64_t>(stats.slices, UINT32_MAX)); }
  int scaffold_vertices(Cell_handle c) const;
  bool settled_long_ago(Cell_handle c, const std::optional<double>& horizon_at) const;
  /// True when a vertex of facet i of c lies behind the horizon.
  bool facet_behind_horizon(Cell_handle c, int i, double horizon_at) const;
  void spread(std::size_t from, std::uint16_t mark, const std::optional<double>& horizon_at);
  void spread_recent(std::size_t from, const std::optional<double>& horizon_at, std::vector<Cell_handle>& blocked);
  bool certainly_closed(Cell_handle from, Cell_handle into);
  void retire();
  /// At a new peak: what keeps the samples still to retire (StreamStats::peak_held_by).
  void count_holders();
  /// Lists v in `to_evict` when evicting and every cell around it (in `scratch`) is dead.
  void evict_if_dead(Vertex_handle v);
  /// True when cell c, around v, keeps v from retiring.
  bool blocks_retirement(Cell_handle c, Vertex_handle v) const;
  bool decided(Cell_handle c, int i) const;
  bool dead(Cell_handle c) const;
  /// Frees the vertices in `to_evict` once they are many enough (rebuild_without_evicted). It
  /// runs as the next slice comes in, before anything else: the last slice's patch has been
  /// handed out by then, and is not held beside the rebuild's archive, where the stream's peak is
  /// set (16M triceratops scan in 50k slices: 334,984 -> 329,508 KB). Not at the end: the
  /// triangulation goes whole after the last steps (release_triangulation).
  void evict();
  void rebuild_without_evicted();
  /// At the end of an evicting stream, once every decision in it is made: frees the whole
  /// triangulation, its vertices counted as evicted (as the rebuild would have), before the held
  /// sheets' last decision adds to the peak.
  void release_triangulation();
  void emit(const std::array<Vertex_handle, 3>& triangle, bool thin);
  /// Hands a thin facet, or a bubble's facet, to `held` (holding()).
  void hold(const std::array<Vertex_handle, 3>& triangle, bool bubble);
  /// The held sheets complete now (all of them with `all`), decided into the patch.
  void take_sheets(bool all);
  /// Counts an emitted triangle whose newest vertex came with slice `newest_arrival`.
  void count_lag(std::uint32_t newest_arrival);
  void touch(Vertex_handle v);
  void touch_cell(Cell_handle c);
  void touch_facet(const core::HalfFacet& h);
  void after_reject(const core::HalfFacet& h) override;
  void after_collapse(const core::HalfFacet& h) override { touch_facet(h); }
  void after_open(const core::HalfFacet& h) override { touch_facet(h); }
  Patch take_patch();
  /// Patch::announce_floor now.
  double announce_floor() const;
  /// Nested passes: the status of a sample for NestedCandidates, the samples it decided handed
  /// on, and the next pass fed them (with `last`, fed and finished), its patch joined to ours.
  NestedCandidates::Status nested_status(Vertex_handle v);
  /// True when a triangle written with v (announced) shows that a swept cell had it: an
  /// eviction's rebuild may have put sealed fillers in place of all its swept cells (the two
  /// nested spheres streamed in 20 slices: 15 samples of the outer one retired so, and 3 were
  /// handed on to the next pass and written twice).
  static bool reached_before_eviction(Vertex_handle v) { return (v->info().flags & kAnnounced) != 0; }
  void decide_nested();
  void feed_nested(bool last);

  /// With the density rule on, the vertices that stay keep their distances to the evicted ones
  /// they may still need (StreamingDensity::keep_leaving_neighbours).
  bool evicting() const { return options.evict || bounded(); }
  bool bounded() const { return options.max_lag > 0; }
  bool nesting() const { return options.mode == core::SurfaceMode::surface && options.nested_passes > 0; }
  /// The default surface and `--open`: thin facets are held until their sheet is complete
  /// (held_sheets.hpp).
  bool holding() const {
    return options.mode == core::SurfaceMode::surface && options.thin_parts != core::ThinParts::drop;
  }

  bool candidate(Cell_handle c) const {
    return !dt.is_infinite(c) && convection->final(c) && !convection->swept(c) && !(c->info().bits & kSealed);
  }

  StreamOptions options;
  FutureRegion future;
  core::Delaunay dt;
  StreamingDensity density;
  std::unique_ptr<Convection> convection;  // once the points span three dimensions
  double bound = -std::numeric_limits<double>::infinity();
  bool finished = false;
  StreamStats stats;
  Patch patch;
  /// The cells that are not final yet, by the bound expected to make them final. A cell may be
  /// destroyed meanwhile and its memory reused by another cell: that one has an entry of its own,
  /// and since finality is certified on the cell found, a stale entry costs a test, not a mistake.
  FinalityQueue waiting;
  std::vector<Vertex_handle> created, recheck;
  std::vector<Vertex_handle> to_evict;  // dead vertices, removed by the next rebuild
  std::vector<Cell_handle> unsealed;
  std::size_t finalized_since_seal = 0;  // finite cells made final since seal() last searched
  std::vector<Cell_handle> scratch;
  std::vector<Cell_handle> region;  // the cells of one region classify_region searched
  std::vector<std::pair<Cell_handle, int>> resealed;  // during an insertion: see boundary_facet()
  HeldSheets held;
  // Nested passes.
  NestedCandidates nested_candidates;
  std::unique_ptr<StreamEngine> nested;     // the next pass, once a point was handed on
  bool nested_pass = false;                 // this stream is a nested pass: too few points is no error
  std::vector<std::pair<std::uint32_t, core::Vec3>> to_hand_on;  // by id: decided, not yet fed to the next pass
  double nested_bound = -std::numeric_limits<double>::infinity();  // the last promise to the next pass
  double nested_floor = -std::numeric_limits<double>::infinity();  // the next pass's last announce_floor
  /// By id, the slice that brought each point handed on and not yet retired by the next pass:
  /// the emission lag of its triangles counts from there.
  std::unordered_map<std::uint64_t, std::uint32_t> nested_arrival;
  /// Emitted triangles by emission lag: lags[k] triangles came k slices after their newest vertex.
  std::vector<std::uint64_t> lags;
  /// Final cells in the triangulation, those left by evictions included.
  std::size_t final_alive = 0;
  // Bounded regime.
  Box scaffold_box;                      // where scaffolding points may go
  std::deque<double> recent_bounds;      // the promises of the last max_lag + 1 slices
  std::uint64_t scaffold_alive = 0;      // scaffolding points in the triangulation, corners included
  std::vector<Vertex_handle> refinement; // refinement points in the triangulation
  struct {
    double sum = 0;
    std::uint64_t count = 0;
    void add(double d) { sum += d, ++count; }
    double mean() const { return sum / double(count); }
  } spacing;                             // sample spacing, measured on each slice
};

void StreamEngine::State::validate(const std::vector<core::Vec3>& points, double next_lower_bound,
                                   const std::vector<std::uint32_t>* ids) const {
  const std::string slice = "slice " + std::to_string(stats.slices);
  if (finished) throw SliceError(slice + ": the stream is finished");
  if (!std::isfinite(next_lower_bound))
    throw SliceError(slice + ": next_lower_bound is not finite");
  if (next_lower_bound < bound)
    throw SliceError(slice + ": next_lower_bound " + std::to_string(next_lower_bound) +
                     " is below the previous promise " + std::to_string(bound));
  if (stats.points + points.size() >= std::numeric_limits<std::uint32_t>::max())
    throw SliceError(slice + ": a stream holds at most 4294967294 points");
  if (ids && ids->size() != points.size())
    throw SliceError(slice + ": " + std::to_string(ids->size()) + " ids for " + std::to_string(points.size()) + " points");
  if (ids) {
    std::vector<std::uint32_t> sorted(*ids);
    std::sort(sorted.begin(), sorted.end());
    if (!sorted.empty() && sorted.back() == std::numeric_limits<std::uint32_t>::max())
      throw SliceError(slice + ": id 4294967295 is reserved");
    const auto repeat = std::adjacent_find(sorted.begin(), sorted.end());
    if (repeat != sorted.end()) throw SliceError(slice + ": id " + std::to_string(*repeat) + " is given twice");
  }
  const Box& b = options.bounds;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const core::Vec3& p = points[i];
    const std::uint64_t id = ids ? (*ids)[i] : stats.points + i;
    const std::string where = slice + ": point " + std::to_string(i) + " (id " + std::to_string(id) + ") ";
    if (!finite(p)) throw SliceError(where + "has a non-finite coordinate");
    if (!inside(p, b))
      throw SliceError(where + describe(p) + " lies outside the bounding box " + describe(b.min) + " - " +
                       describe(b.max));
    if (coordinate(p, options.axis) < bound)
      throw SliceError(where + describe(p) + " lies below the bound " + std::to_string(bound) +
                       " promised by the previous slice");
  }
}

void StreamEngine::State::boundary_facet(Cell_handle c, int i) {
  // A sealed cell a later point destroys (one sealed before it was final, seal()) leaves a sealed
  // cell on its boundary facet where a decision depends on it: a facet written between it and a
  // swept cell, or a retired vertex, all of whose cells must stay swept or sealed.
  if (!(c->info().bits & kSealed)) return;
  Cell_handle out = c->neighbor(i);
  const int back = out->index(c);
  bool keep = convection->swept(out) && convection->rejected(out, back);
  for (int k = 1; k < 4 && !keep; ++k) keep = (c->vertex((i + k) & 3)->info().flags & kRetired) != 0;
  if (keep) resealed.emplace_back(out, back);
}

void StreamEngine::State::inserted(Vertex_handle) {
  for (const auto& [out, i] : resealed) {
    Cell_handle t = out->neighbor(i);
    t->info().bits |= kSealed;
    ++stats.resealed;
    touch_cell(t);  // a vertex whose cells are all sealed now would not be looked at again
  }
  resealed.clear();
}

void StreamEngine::State::wait_for(Cell_handle c) {
  waiting.push(future.final_threshold(dt, c), c);
}

void StreamEngine::State::compact_waiting() {
  // Entries of destroyed or final cells pile up as slices retriangulate the front: drop them
  // when they outnumber the live waiting cells.
  const std::size_t live = dt.number_of_cells() - final_alive;
  if (waiting.size() < 2 * live + 4096) return;
  waiting.erase_if([&](Cell_handle c) { return !dt.tds().cells().is_used(c) || convection->final(c); });
}

void StreamEngine::State::advance() {
  if (dt.dimension() < 3) return;
  StreamStats::Seconds& t = stats.seconds;
  timed(t.convection, [&] {
    if (!convection) {
      start_convection();
    } else {
      wait_for_new_cells();
    }
    sweep_final();
  });
  timed(t.refinement, [&] { refine(); });
  timed(t.sealing, [&] { seal(); });
  timed(t.retirement, [&] {
    retire();
    if (nesting()) decide_nested();
  });
}

void StreamEngine::State::sweep_final() {
  update_finality();
  convection->retry_pending();
  convection->shrink(this);
}

void StreamEngine::State::start_convection() {
  if (bounded()) {
    // The box's corners are scaffolding from the start: the hull is the box, so every infinite
    // cell is final at once and the front starts there, ahead of the samples' own hull.
    for (const core::Point& corner : box_corners(scaffold_box)) {
      Vertex_handle v = dt.insert(corner);
      v->info().scaffold = true;
      v->info().flags |= kCorner;
      ++scaffold_alive;
    }
  }
  convection = std::make_unique<Convection>(dt, core::ConvectionParams{options.pocket_ratio, options.pocket_k},
                                            Convection::Regime::streaming, &density, &future);
  for (auto c = dt.all_cells_begin(); c != dt.all_cells_end(); ++c) wait_for(c);
  created.clear();
}

void StreamEngine::State::wait_for_new_cells() {
  // Every cell made since the last call is incident to a vertex listed in `created`, one that
  // was inserted (removals find their new cells themselves, remove_scaffold_above).
  for (Vertex_handle v : created) {
    scratch.clear();
    dt.incident_cells(v, std::back_inserter(scratch));
    for (Cell_handle c : scratch) {
      if (!(c->info().bits & core::kFreshCell)) continue;
      c->info().bits &= ~core::kFreshCell;
      wait_for(c);
    }
  }
  created.clear();
}

void StreamEngine::State::refine() {
  // The bounded regime's horizon: a half-facet still waiting for a cell that reaches below the
  // horizon (horizon()) gets that cell refined (paper 001 section 3.2, "Rule") until
  // the cells it meets are final, and the convection goes on through them. A refinement point
  // keeps `clearance` from every point: a circumcenter of a cell too big to be final near the
  // target has more, and the clearance bounds how many points one slice can add.
  const std::optional<double> horizon_at = horizon();
  if (!horizon_at || !options.refine) return;
  const double target = *horizon_at;
  const double clearance = (bound - target) / 8;
  // The cells to refine, each keyed by its sorted points: they are refined in an order and from a
  // side fixed by the geometry alone, since the memory layout of the cells, hence the order of
  // the lists, differs from run to run (CGAL's removal), and the points inserted first shape
  // the rest.
  std::vector<std::pair<std::array<core::Point, 4>, Cell_handle>> ordered;
  for (;;) {
    ordered.clear();
    for (const core::HalfFacet& h : convection->pending_half_facets()) {
      Cell_handle t = h.hidden();
      if (dt.is_infinite(t) || convection->final(t) || (t->info().bits & (kMark | kRefused))) continue;
      std::array<core::Point, 4> key;
      for (int k = 0; k < 4; ++k) key[k] = t->vertex(k)->point();
      auto behind = [&](const core::Point& q) { return coordinate(q, options.axis) < target; };
      if (std::none_of(key.begin(), key.end(), behind)) continue;
      std::sort(key.begin(), key.end());
      t->info().bits |= kMark;
      ordered.emplace_back(key, t);
    }
    for (const auto& entry : ordered) entry.second->info().bits &= ~kMark;
    std::sort(ordered.begin(), ordered.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    std::size_t inserted = 0;
    for (const auto& [key, t] : ordered) {
      // An earlier insertion of this round may have destroyed t (and reused its memory).
      if (!dt.tds().cells().is_used(t) || (t->info().bits & core::kFreshCell) || convection->final(t)) continue;
      // The front enters through the largest facet toward a swept cell.
      int entered = -1;
      double largest = -1;
      for (int i = 0; i < 4; ++i) {
        if (!convection->swept(t->neighbor(i))) continue;
        const double area = CGAL::squared_area(t->vertex((i + 1) & 3)->point(), t->vertex((i + 2) & 3)->point(),
                                               t->vertex((i + 3) & 3)->point());
        if (area > largest) largest = area, entered = i;
      }
      if (entered < 0) continue;
      // Clear of the samples by twice the cell's longest edge between samples too: scaffolding
      // next to the sampled surface could break its facets and let the sweep through.
      double spacing = 0;
      for (int a = 0; a < 4; ++a)
        for (int b = a + 1; b < 4; ++b)
          if (!t->vertex(a)->info().scaffold && !t->vertex(b)->info().scaffold)
            spacing = std::max(spacing, std::sqrt(CGAL::squared_distance(t->vertex(a)->point(), t->vertex(b)->point())));
      const double keep = std::max(clearance, 2 * spacing);
      // The first acceptable of three points, each tested once (the test walks the point's
      // conflict region): the paper's (refinement_point), a point inside t clear of the front
      // (inner_refinement_point), and, where both lie in the circumsphere of a swept cell behind,
      // the circumcenter moved toward the bound, away from them (the 16M triceratops scan in 50k
      // slices, first 4.2M points: without it the outside above the back waited behind refused
      // cells from slice 50 on, every sample held, peak 2,214,584 vertices; with it 734,905).
      std::optional<core::Point> p;
      Cell_handle refused_by;
      for (int choice = 0; choice < 3 && !p; ++choice) {
        const std::optional<core::Point> q =
            choice == 0   ? refinement_point(t, scaffold_box)
            : choice == 1 ? inner_refinement_point(t, entered, scaffold_box)
                          : pole_refinement_point(t, bound - keep, options.axis, scaffold_box);
        if (q && acceptable(*q, t, keep, refused_by)) p = q;
      }
      if (!p) {
        // What refused the points stays while t does: a swept or sealed cell in conflict stays
        // (refinement never destroys one), and points only come closer.
        t->info().bits |= kRefused;
        ++stats.refinement_refused;
        continue;
      }
      Vertex_handle v = dt.insert(*p, t);
      v->info().scaffold = true;
      v->info().slice = slice_number();
      refinement.push_back(v);
      created.push_back(v);
      ++scaffold_alive;
      ++stats.scaffold_inserted;
      ++inserted;
    }
    if (inserted == 0) return;
    wait_for_new_cells();
    sweep_final();
  }
}

void StreamEngine::State::insert_face_points(double next_bound) {
  if (!options.refine || !options.face_scaffolding || spacing.count == 0) return;
  const double grid = kFaceSpacing * core::norm(core::sub(options.bounds.max, options.bounds.min));
  // Only far from the samples (the grid lies half the scaffolding margin outside the box): a
  // grid a few spacings away changes the surface's decisions (kFaceSafeSpacings). Only
  // where the box is wide across the sweep: around an object thinner than the grid the cells
  // are no smaller with it, and its points ahead of the bound hold the newest cells longer.
  const double margin = face_margin(options.bounds);
  const int a = static_cast<int>(options.axis);
  const core::Vec3 extent = core::sub(options.bounds.max, options.bounds.min);
  const double across = std::min(coordinate(extent, static_cast<Axis>((a + 1) % 3)), coordinate(extent, static_cast<Axis>((a + 2) % 3)));
  const double least = std::max(options.face_least_spacings, kFaceSafeSpacings);
  if (margin < least * spacing.mean() || across < kFaceLeastCells * grid) return;
  if (next_bound <= bound) return;
  // Once the convection runs, a point goes in only where it destroys cells of empty space
  // alone: cells with two scaffolding vertices (the point's facets always open: in a star of
  // samples it would let the sweep into space that in-core stays behind facets of samples; with
  // one, the 16M triceratops scan held 470,746 vertices at its peak, 209,145 of them by final
  // cells neither swept nor sealed, against 377,349 with two: README "Face scaffolding"),
  // none final (a final cell's circumsphere may reach outside the stream's box ahead of the
  // bound, where these points lie), none sealed (a sealed cell's replacements would be sealed
  // too, with the point in facets toward swept cells: output).
  auto clear = [&](const core::Point& p, Cell_handle& hint) {
    if (!convection) return true;
    core::Delaunay::Locate_type type;
    int li = 0, lj = 0;
    hint = dt.locate(p, type, li, lj, hint);
    if (type == core::Delaunay::VERTEX) return false;
    scratch.assign(1, hint);
    hint->info().bits |= kMark;
    bool ok = true;
    for (std::size_t q = 0; q < scratch.size() && ok; ++q) {
      Cell_handle t = scratch[q];
      ok = !dt.is_infinite(t) && scaffold_vertices(t) >= 2 && !(t->info().bits & kSealed) && !convection->final(t);
      for (int i = 0; i < 4 && ok; ++i) {
        Cell_handle n = t->neighbor(i);
        if ((n->info().bits & kMark) || dt.side_of_sphere(n, p, true) != CGAL::ON_BOUNDED_SIDE) continue;
        n->info().bits |= kMark;
        scratch.push_back(n);
      }
    }
    for (Cell_handle t : scratch) t->info().bits &= ~kMark;
    return ok;
  };
  Cell_handle hint;
  for (const core::Point& p : face_points(options.bounds, options.axis, bound, next_bound, grid)) {
    if (!clear(p, hint)) {
      ++stats.face_scaffold_refused;
      continue;
    }
    Vertex_handle v = dt.insert(p, hint);
    hint = v->cell();
    v->info().scaffold = true;
    v->info().flags |= kFace;
    created.push_back(v);
    ++scaffold_alive;
    ++stats.face_scaffold_inserted;
  }
}

bool StreamEngine::State::acceptable(const core::Point& p, Cell_handle near, double clearance,
                                     Cell_handle& refused_by) {
  // Far enough from every point, and destroying no decision: no finite swept cell and no sealed
  // cell may be in conflict with p. A final unswept cell that is not sealed may: nothing was
  // decided behind its facets that depends on it (a rejection depends on the half-ball alone), it
  // goes from the lists, and the cells that replace it start waiting. A point on the hull (a face
  // of the scaffolding box) destroys infinite cells, swept at once: they lose their pending
  // half-facets, and the infinite cells that replace them are swept in turn.
  auto forbidden = [&](Cell_handle t) {
    return (convection->swept(t) && !dt.is_infinite(t)) || (t->info().bits & kSealed);
  };
  // Nor may p sit behind a facet of samples that the front opens now: the convection would
  // enter p's star there and, through p's facets (which always open), sweep every cell of it,
  // where in-core the sweep enters one cell and stops at the samples' facets behind it. p's star
  // is the space p conflicts with, the whole inside of a sampled sphere for its center (30k
  // points on the unit sphere, seed 2: the front opened a sliver's facet next to that star and
  // swept the inside, turning the surface inside out).
  auto sample_facet = [&](Cell_handle t, int i) {
    for (int k = 1; k < 4; ++k) {
      Vertex_handle v = t->vertex((i + k) & 3);
      if (dt.is_infinite(v) || v->info().scaffold) return false;
    }
    return true;
  };
  // Nearly every refusal is for a swept cell around `near`'s sample vertices (1M triceratops:
  // 98%): looked at first, it spares the search below a walk through the whole conflict region,
  // which is connected and would find that cell too (often after thousands of cells). Not around
  // scaffolding: a corner of the box has cells all along the box (that look took 90% of the
  // refinement's time at 1M). The three points tried for one cell lie close together: the cell
  // that refused one often refuses the next (4M triceratops: 411k of 740k refusals), and is
  // looked at first.
  auto in_conflict = [&](Cell_handle t) { return dt.side_of_sphere(t, p, true) == CGAL::ON_BOUNDED_SIDE; };
  if (refused_by != Cell_handle() && in_conflict(refused_by)) return false;
  for (int k = 0; k < 4; ++k) {
    if (dt.is_infinite(near->vertex(k)) || near->vertex(k)->info().scaffold) continue;
    scratch.clear();
    dt.incident_cells(near->vertex(k), std::back_inserter(scratch));
    for (Cell_handle t : scratch)
      if (forbidden(t) && in_conflict(t)) {
        refused_by = t;
        return false;
      }
  }
  core::Delaunay::Locate_type type;
  int li = 0, lj = 0;
  Cell_handle c = dt.locate(p, type, li, lj, near);
  if (type == core::Delaunay::VERTEX) return false;
  // The cells in conflict with p (with the symbolic perturbation insertion uses) are connected
  // and include c; p's nearest point is a vertex of one of them (it becomes p's neighbour).
  scratch.assign(1, c);
  c->info().bits |= kMark;
  bool ok = true;
  std::size_t destroyed_final = 0, destroyed_unsealed = 0;
  for (std::size_t q = 0; q < scratch.size() && ok; ++q) {
    Cell_handle t = scratch[q];
    if (forbidden(t)) {
      ok = false;
      refused_by = t;
    }
    destroyed_final += convection->final(t);
    destroyed_unsealed += convection->final(t) && !dt.is_infinite(t);
    for (int k = 0; k < 4; ++k)
      if (!dt.is_infinite(t->vertex(k)) && CGAL::squared_distance(p, t->vertex(k)->point()) < clearance * clearance)
        ok = false;
    for (int i = 0; i < 4 && ok; ++i) {
      Cell_handle n = t->neighbor(i);
      if (n->info().bits & kMark) continue;
      if (!in_conflict(n)) {
        if (convection->swept(n) && sample_facet(t, i) && convection->openable({n, n->index(t)}) == Convection::Openness::yes)
          ok = false;  // the front would open into p's star
        continue;
      }
      n->info().bits |= kMark;
      scratch.push_back(n);
    }
  }
  if (ok) {
    auto gone = [&](Cell_handle t) { return (t->info().bits & kMark) != 0; };
    if (destroyed_final > destroyed_unsealed)
      convection->erase_pending_if([&](const core::HalfFacet& h) { return gone(h.cell); });
    if (destroyed_unsealed > 0) unsealed.erase(std::remove_if(unsealed.begin(), unsealed.end(), gone), unsealed.end());
    final_alive -= destroyed_final;
  }
  for (Cell_handle t : scratch) t->info().bits &= ~kMark;
  return ok;
}

void StreamEngine::State::remove_scaffold_above() {
  // Paper 001 section 3.2: before a slice is loaded, the scaffolding above the loaded region
  // goes, so that it cannot interfere with the new points. Its cells are not final (a final
  // cell's circumsphere lies below the bound, and so do its vertices), so no decision is undone;
  // a point outside the stream's box may have final cells (no later point reaches them): it
  // stays, harmless. The points off the hull go together (hole_refill.hpp), the others (and all
  // of them when ties keep the refill from matching) one by one; the cells that fill a hole are
  // found from the cells around it, which the removal keeps.
  std::size_t kept = 0;
  std::vector<Cell_handle> around;
  std::vector<Vertex_handle> going, on_hull;
  for (Vertex_handle v : refinement) {
    // Most lie below the bound: the coordinate first, the cells (a scaffolding point may have
    // thousands) only for the others.
    if (coordinate(v->point(), options.axis) < bound) {
      refinement[kept++] = v;
      continue;
    }
    around.clear();
    dt.incident_cells(v, std::back_inserter(around));
    if (std::any_of(around.begin(), around.end(), [&](Cell_handle c) { return convection->final(c); })) {
      refinement[kept++] = v;
      continue;
    }
    const bool hull = std::any_of(around.begin(), around.end(), [&](Cell_handle c) { return dt.is_infinite(c); });
    (hull ? on_hull : going).push_back(v);
  }
  refinement.resize(kept);
  scaffold_alive -= going.size() + on_hull.size();
  stats.scaffold_removed += going.size() + on_hull.size();
  if (!going.empty()) {
    for (Vertex_handle v : going) v->info().flags |= kRemoving;
    HoleRefill refill(dt, going, kRemoving, kMark);
    if (refill.possible()) {
      for (Cell_handle c : refill.apply()) wait_for_fresh(c);
    } else {
      ++stats.scaffold_refills_refused;
      on_hull.insert(on_hull.end(), going.begin(), going.end());
    }
  }
  for (Vertex_handle v : on_hull) {
    around.clear();
    dt.incident_cells(v, std::back_inserter(around));
    for (Cell_handle& c : around) c = c->neighbor(c->index(v));
    dt.remove(v);
    for (Cell_handle c : around)
      for (int i = 0; i < 4; ++i) wait_for_fresh(c->neighbor(i));
  }
}

void StreamEngine::State::wait_for_fresh(Cell_handle seed) {
  // Every fresh cell connected to `seed` through fresh cells starts waiting.
  if (!(seed->info().bits & core::kFreshCell)) return;
  std::vector<Cell_handle> stack{seed};
  seed->info().bits &= ~core::kFreshCell;
  while (!stack.empty()) {
    Cell_handle c = stack.back();
    stack.pop_back();
    wait_for(c);
    for (int i = 0; i < 4; ++i) {
      Cell_handle n = c->neighbor(i);
      if (!(n->info().bits & core::kFreshCell)) continue;
      n->info().bits &= ~core::kFreshCell;
      stack.push_back(n);
    }
  }
}

void StreamEngine::State::update_finality() {
  waiting.take_below(bound, future.empty(), [&](Cell_handle c) {
    if (!dt.tds().cells().is_used(c) || convection->final(c)) return false;
    if (!future.cell_is_final(dt, c)) return true;  // the estimate was low: look again after the next slice
    convection->finalize(c);
    ++stats.final_cells;
    ++final_alive;
    // A final cell blocks retirement until it is swept or sealed, and those events touch its
    // vertices; an infinite cell is swept right away.
    if (dt.is_infinite(c)) {
      for (int i = 0; i < 4; ++i) touch(c->vertex(i));
    } else {
      unsealed.push_back(c);
      ++finalized_since_seal;
    }
    return false;
  });
  compact_waiting();
}

bool StreamEngine::State::certainly_closed(Cell_handle from, Cell_handle into) {
  // `into` is final, so the half-facet toward it has a fixed hidden apex: its openness is certain
  // unless the density rule still waits for a rho. One the convection rejected was found closed
  // for good: with a final hidden cell, or a settled half-ball no later apex can enter. One the
  // front went through (open) with `into` unswept lets the front into nothing more: the
  // convection never tests an open half-facet again. That happens where a later point destroyed
  // the cell the front had entered, an eviction's filler in its place ("Eviction"); counted as
  // a link, the new cell there tied the object's inside to the front to the end (the 16M
  // triceratops scan with face scaffolding, forty-first session).
  const int i = from->index(into);
  return convection->rejected(from, i) || convection->open(from, i) ||
         convection->openable({from, i}) == Convection::Openness::no;
}

int StreamEngine::State::scaffold_vertices(Cell_handle c) const {
  int n = 0;
  for (int k = 0; k < 4; ++k) n += c->vertex(k)->info().scaffold;
  return n;
}

bool StreamEngine::State::has_scaffold(Cell_handle c) const { return scaffold_vertices(c) > 0; }

bool StreamEngine::State::has_recent_scaffold(Cell_handle c) const {
  for (int k = 0; k < 4; ++k) {
    const core::VertexInfo& v = c->vertex(k)->info();
    if (v.scaffold && ((v.flags & (kCorner | kFace)) || std::uint64_t{v.slice} + options.max_lag >= stats.slices)) return true;
  }
  return false;
}

std::optional<double> StreamEngine::State::horizon() const {
  // The promise of max_lag slices ago, and at least horizon_room() behind the bound: thin slices
  // give no cell the room to become final within a few of them, and refinement needs room to
  // stay clear of the samples.
  if (!bounded() || future.empty() || recent_bounds.size() <= options.max_lag || spacing.count == 0)
    return std::nullopt;
  return std::min(recent_bounds.front(), bound - horizon_room());
}

double StreamEngine::State::horizon_room() const {
  const double diagonal = core::norm(core::sub(options.bounds.max, options.bounds.min));
  const double own = std::clamp(kHorizonDiagonalShare * diagonal, kHorizonLeastSpacings * spacing.mean(),
                                kHorizonSpacings * spacing.mean());
  return std::max(options.horizon_depth * diagonal, own);
}

void StreamEngine::State::measure_spacing(const std::vector<Vertex_handle>& fresh) {
  // The distance from a new sample to its nearest sample, on up to 64 samples of each slice (the
  // nearest neighbour is a Delaunay neighbour).
  std::vector<Vertex_handle> adjacent;
  for (std::size_t i = 0; i < fresh.size() && i < 64; ++i) {
    adjacent.clear();
    dt.finite_adjacent_vertices(fresh[i], std::back_inserter(adjacent));
    double nearest = std::numeric_limits<double>::infinity();
    for (Vertex_handle w : adjacent)
      if (!w->info().scaffold) nearest = std::min(nearest, CGAL::squared_distance(fresh[i]->point(), w->point()));
    if (std::isfinite(nearest)) spacing.add(std::sqrt(nearest));
  }
}

bool StreamEngine::State::beyond_horizon(Cell_handle c, const std::optional<double>& horizon_at) const {
  // A cell still not final although it reaches below the horizon: the bounded regime stops
  // waiting for it (see seal()).
  if (!horizon_at || dt.is_infinite(c) || convection->final(c)) return false;
  for (int k = 0; k < 4; ++k)
    if (coordinate(c->vertex(k)->point(), options.axis) < *horizon_at) return true;
  return false;
}

void StreamEngine::State::spread(std::size_t from, std::uint16_t mark, const std::optional<double>& horizon_at) {
  // Marks every candidate cell that a chain of half-facets not certainly closed links to the
  // cells scratch[from..], which carry `mark`; with a horizon, the chains may also pass through
  // the cells beyond it, as they stand now: a half-facet into or out of such a cell counts only
  // when it is open as the cells and rho stand (Convection::Rho::now). A density test that waits
  // for a rho near the bound would otherwise link the waiting front outside to the inside of a
  // closed object through the cells that straddle the horizon, and keep the whole inside (4M
  // triceratops scan, horizon 0.5%: up to 1.6M cells) waiting slice after slice. A chain enters a
  // cell beyond the horizon only through a facet reaching behind the horizon: one whose vertices
  // all came since is still taking shape (the 16M scan: a wide facet on a flat sole, its samples
  // at the bound, opened by the density rule into a leg, so that the chain held the body's
  // inside for ten slices).
  for (std::size_t q = from; q < scratch.size(); ++q) {
    Cell_handle t = scratch[q];
    const bool t_beyond = beyond_horizon(t, horizon_at);
    for (int i = 0; i < 4; ++i) {
      Cell_handle u = t->neighbor(i);
      if (u->info().bits & (kMark | kHorizonMark)) continue;
      const bool u_beyond = beyond_horizon(u, horizon_at);
      const bool enter = t_beyond || u_beyond
                             ? ((u_beyond && facet_behind_horizon(t, i, *horizon_at)) || candidate(u)) &&
                                   convection->openable({t, i}, Convection::Rho::now) == Convection::Openness::yes
                             : candidate(u) && !certainly_closed(t, u);
      if (!enter) continue;
      u->info().bits |= mark;
      scratch.push_back(u);
    }
  }
}

bool StreamEngine::State::facet_behind_horizon(Cell_handle c, int i, double horizon_at) const {
  for (int k = 1; k < 4; ++k) {
    Vertex_handle v = c->vertex((i + k) & 3);
    if (!dt.is_infinite(v) && coordinate(v->point(), options.axis) < horizon_at) return true;
  }
  return false;
}

bool StreamEngine::State::settled_long_ago(Cell_handle c, const std::optional<double>& horizon_at) const {
  // Loaded max_lag slices ago: every vertex lies behind the horizon, so the decision on the cell
  // has been relevant that long.
  if (!horizon_at || dt.is_infinite(c)) return false;
  for (int k = 0; k < 4; ++k)
    if (coordinate(c->vertex(k)->point(), options.axis) >= *horizon_at) return false;
  return true;
}

void StreamEngine::State::spread_recent(std::size_t from, const std::optional<double>& horizon_at,
                                        std::vector<Cell_handle>& blocked) {
  // As spread(), for the chains that start in front of the horizon (at a cell not final yet, or
  // at a swept cell whose half-facet waits for a rho): they mark only the cells that reach in
  // front of the horizon; a cell loaded longer ago that such a chain reaches goes to `blocked`
  // (the forced rule of seal()).
  for (std::size_t q = from; q < scratch.size(); ++q) {
    Cell_handle t = scratch[q];
    for (int i = 0; i < 4; ++i) {
      Cell_handle u = t->neighbor(i);
      if ((u->info().bits & (kMark | kHorizonMark)) || !candidate(u) || certainly_closed(t, u)) continue;
      if (settled_long_ago(u, horizon_at)) {
        blocked.push_back(u);
        continue;
      }
      u->info().bits |= kMark;
      scratch.push_back(u);
    }
  }
}

void StreamEngine::State::seal() {
  // A final unswept cell is sealed (never to be swept) unless a chain of half-facets that are not
  // certainly closed links it to a cell that may still open it: a cell not final yet, or a swept
  // cell whose half-facet waits. Search that reachable set; the rest is sealed.
  // The bounded regime's forced rule: a cell beyond the horizon (beyond_horizon) is taken as it
  // stands, so a chain counts through it only when it comes from the waiting front (or from
  // scaffolding, which is empty space to be swept); and a cell loaded before the horizon
  // (settled_long_ago) counts only the chains from the waiting front's cells beyond the horizon,
  // not those that start in front of it (at a cell not final yet, or at a swept cell whose
  // half-facet toward a final cell waits for a rho, which is not final only near the bound).
  // What the front cannot reach, the inside of a closed object whose big cells would wait for
  // the object's end, or whose facets the density rule opens into one region reaching the newest
  // slice, is sealed by force, and the cells sealed so, which the exact rule would have kept
  // waiting, are counted.
  // In the exact regime the search, which costs the whole unsealed list, runs again only once the
  // cells made final since its last run number at least half that list (and at the end): what it
  // seals only comes later, and the cost stays linear in the stream where a closed object's
  // inside would make it quadratic.
  if (!bounded() && !future.empty() && 2 * finalized_since_seal < unsealed.size()) return;
  finalized_since_seal = 0;
  const std::optional<double> horizon_at = horizon();
  std::size_t kept = 0;
  for (Cell_handle t : unsealed)
    if (candidate(t)) unsealed[kept++] = t;
  unsealed.resize(kept);
  scratch.clear();
  auto reach = [&](Cell_handle c) {
    c->info().bits |= kMark;
    scratch.push_back(c);
  };
  std::vector<Cell_handle> horizon_seeds, recent_seeds;
  for (Cell_handle t : unsealed) {
    bool horizon = false, recent = false;
    for (int i = 0; i < 4 && !(t->info().bits & kMark); ++i) {
      Cell_handle n = t->neighbor(i);
      if (candidate(n) || (n->info().bits & kSealed) || certainly_closed(n, t)) continue;
      if (beyond_horizon(n, horizon_at)) {
        horizon = true;
      } else if (!horizon_at) {
        reach(t);
      } else {
        recent = true;
      }
    }
    if (t->info().bits & kMark) continue;
    if (recent) recent_seeds.push_back(t);
    if (horizon) horizon_seeds.push_back(t);
  }
  // The waiting front beyond the horizon: its half-facets taken as they stand too (spread()), or
  // a surface facet waiting for its cell inside links the front to the whole inside, which then
  // is never sealed (the 16M scan's first 4.2M points at a 0.25% horizon: 12 slices held).
  for (const core::HalfFacet& h : convection->pending_half_facets()) {
    Cell_handle u = h.hidden();
    if (!(u->info().bits & kMark) && beyond_horizon(u, horizon_at) &&
        convection->openable(h, Convection::Rho::now) == Convection::Openness::yes)
      reach(u);
  }
  spread(0, kMark, horizon_at);
  const std::size_t from_front = scratch.size();
  for (Cell_handle t : recent_seeds) {
    if (t->info().bits & kMark) continue;
    if (settled_long_ago(t, horizon_at)) {
      horizon_seeds.push_back(t);
    } else {
      reach(t);
    }
  }
  spread_recent(from_front, horizon_at, horizon_seeds);
  // What only the horizon's cells could still open, one connected region at a time: sealed by
  // force unless the region holds recent scaffolding (empty space, to be swept: a sealed cell's
  // facets are output) or is a dent: a region of at most max(12 r, r^2 / 2) cells, r the horizon's
  // depth in sample spacings (r^2 counts the samples on a patch of the surface as wide as the
  // depth; both bounds measured, README "Bounded regime"). The forced rule exists for the inside
  // of a closed object, a region of many cells; a dent in the surface next to the horizon is
  // swept in-core from far ahead (6 to 68 slices later on a thin-sliced scan), and sealing it
  // wrote its facets and made handles. A dent waits as the exact regime would. Scaffolding that
  // refinement put in more than max_lag slices ago and the front has not swept is no longer
  // taken for space to be swept: such points land inside objects too, where the front waited
  // for a cell behind the surface, and a region holding them grew with the inside behind them
  // to the end (the 16M triceratops scan's tail: one region of 161,679 cells at slice 299, held
  // by 1,303 cells with scaffolding from slice 275). Its cells with scaffolding stay, as in
  // seal_inside(), so that no facet through scaffolding is written.
  const double depth = horizon_at ? horizon_room() / spacing.mean() : 0;  // no horizon: no seeds
  const double dent_cells = std::max(12 * depth, depth * depth / 2);
  for (Cell_handle t : horizon_seeds) {
    if (t->info().bits & (kMark | kHorizonMark)) continue;
    const std::size_t first = scratch.size();
    t->info().bits |= kHorizonMark;
    scratch.push_back(t);
    spread(first, kHorizonMark, std::nullopt);
    const auto from = scratch.begin() + first;
    const bool waits = static_cast<double>(scratch.size() - first) <= dent_cells ||
                       std::any_of(from, scratch.end(), [&](Cell_handle c) { return has_recent_scaffold(c); });
    std::size_t stay = 0;
    for (auto c = from; c != scratch.end(); ++c) {
      if (!waits && !has_scaffold(*c)) continue;
      (*c)->info().bits |= kMark;
      ++stay;
    }
    stats.forced_seals += scratch.size() - first - stay;
    if (!waits && stay > 0) stats.sealed_past_old_scaffolding += scratch.size() - first - stay;
  }
  // The cells taken now are sealed a region at a time: a bubble's (core/bubbles.hpp) once the
  // region is known, its facets unwritten; a region that may still be one waits, also for a cell
  // beyond the horizon (not final), swept or sealed in time (taken as no bubble, the 200k shark
  // scan at 0.05% noise in 10k slices wrote 32 one-cell bubbles beside its sheet as closed
  // tetrahedra; the bubble holds a few cells).
  auto role = [&](Cell_handle n) {
    if (convection->swept(n)) return core::RegionRole::outside;
    if (n->info().bits & kSealed) return core::RegionRole::large;
    return candidate(n) && !(n->info().bits & kMark) ? core::RegionRole::member : core::RegionRole::undecided;
  };
  const std::size_t bubble_cells = options.mode == core::SurfaceMode::surface ? options.bubble_cells : 0;
  kept = 0;
  for (Cell_handle t : unsealed) {
    if (t->info().bits & kSealed) continue;  // sealed with another cell of its region
    if (t->info().bits & kMark) {
      unsealed[kept++] = t;
      continue;
    }
    region.assign(1, t);
    const core::RegionVerdict verdict = bubble_cells == 0 ? core::RegionVerdict::large
                                                           : core::classify_region(t, bubble_cells, role, region);
    if (verdict == core::RegionVerdict::undecided) {
      unsealed[kept++] = t;
      continue;
    }
    seal_cells(region, verdict == core::RegionVerdict::bubble);
  }
  unsealed.resize(kept);
  if (horizon_at) seal_inside(*horizon_at, dent_cells);
  for (Cell_handle t : scratch) t->info().bits &= ~(kMark | kHorizonMark);
}

void StreamEngine::State::seal_cells(const std::vector<Cell_handle>& cells, bool bubble) {
  for (Cell_handle m : cells) m->info().bits |= kSealed | (bubble ? Convection::kBubble : 0);
  for (Cell_handle m : cells) {
    touch_cell(m);
    for (int i = 0; i < 4; ++i) {
      Cell_handle s = m->neighbor(i);
      if (evicting()) touch_cell(s);  // its facet toward m is decided now: s may be dead
      if (!convection->swept(s)) continue;
      if (bubble) {
        ++stats.bubble_triangles;
        if (holding()) hold(core::outward_facet(m, i), true);
      } else if (convection->rejected(s, s->index(m))) {
        emit(core::outward_facet(m, i), false);
      }
    }
  }
}

void StreamEngine::State::seal_inside(double horizon_at, double dent_cells) {
  // The inside of a closed object behind the horizon, sealed as it stands before it is final:
  // cells beyond the horizon (a vertex behind it) that seal()'s search did not reach from the
  // waiting front (kMark, still set), linked by half-facets that may open to a sealed cell. A
  // later point that destroys one leaves sealed cells in its place where a decision depends on
  // it (boundary_facet()). The cells that straddle the horizon count too: the inside's long
  // cells reaching from behind it into the newest slices held their older samples (the 16M
  // triceratops scan in 50k slices: 205,540 of the 598,294 vertices at the peak; README
  // "The inside sealed as it stands").
  auto stands = [&](Cell_handle c) { return left_beyond_horizon(c, horizon_at) && !has_scaffold(c); };
  // The surface seen from inside: a swept neighbour rejected the facet toward the cell.
  auto behind_surface = [&](Cell_handle c) {
    for (int i = 0; i < 4; ++i) {
      Cell_handle n = c->neighbor(i);
      if (!dt.is_infinite(n) && convection->swept(n) && convection->rejected(n, n->index(c))) return true;
    }
    return false;
  };
  const std::size_t first = scratch.size();
  std::vector<Cell_handle> surface_seeds;  // for seal_behind_surface()
  for (auto c = dt.finite_cells_begin(); c != dt.finite_cells_end(); ++c) {
    if (!stands(c)) continue;
    bool seeded = false;
    for (int i = 0; i < 4 && !seeded; ++i) {
      Cell_handle n = c->neighbor(i);
      seeded = !dt.is_infinite(n) && (n->info().bits & (kSealed | Convection::kBubble)) == kSealed &&
               convection->openable({n, n->index(c)}) != Convection::Openness::no;
    }
    if (seeded) {
      c->info().bits |= kHorizonMark;
      scratch.push_back(c);
    } else if (behind_surface(c)) {
      surface_seeds.push_back(c);
    }
  }
  for (std::size_t q = first; q < scratch.size(); ++q) {
    Cell_handle t = scratch[q];
    for (int i = 0; i < 4; ++i) {
      Cell_handle u = t->neighbor(i);
      if (!stands(u) || convection->openable({t, i}) == Convection::Openness::no) continue;
      u->info().bits |= kHorizonMark;
      scratch.push_back(u);
    }
  }
  std::vector<Cell_handle> inside(scratch.begin() + first, scratch.end());
  seal_behind_surface(horizon_at, dent_cells, surface_seeds, inside);
  stats.forced_seals += inside.size();
  stats.sealed_unfinished += inside.size();
  seal_cells(inside, false);
}

void StreamEngine::State::seal_behind_surface(double horizon_at, double dent_cells,
                                              const std::vector<Cell_handle>& seeds, std::vector<Cell_handle>& inside) {
  // The inside that no sealed cell touches: where an object widens faster than the bound moves
  // (the triceratops' frill), its inside is long cells, none final, all reaching past the bound;
  // seal() has no final cell there to seal, and the inside, with the samples of the surface
  // around it, waited for the bound to pass (the 40M scan's first 6.7M points: 193,669 samples
  // were held behind the horizon, now 0; README "The inside behind the surface"). A region of
  // the cells beyond the horizon, not reached from the waiting front, next to a swept cell
  // through a facet it rejected (the surface seen from inside), is sealed as it stands when
  // nothing can enter it as the cells stand: no hull cell, no final cell still undecided, no
  // swept or reached cell whose half-facet into it opens (Rho::now), and it is larger than a
  // dent (seal()). The cells in front of the horizon do not count, as in seal(). Its cells with
  // scaffolding stay (as in seal_inside()).
  // May a cell outside the region enter it through facet i of its cell t, as the cells stand?
  auto enters = [&](Cell_handle t, int i) {
    Cell_handle u = t->neighbor(i);
    if (dt.is_infinite(u)) return true;
    if (convection->swept(u)) {
      if (convection->rejected(u, u->index(t))) return false;  // the surface
    } else if (!(u->info().bits & kMark)) {
      return convection->final(u);  // a final cell not decided yet; else one in front of the horizon
    }
    return convection->openable({u, u->index(t)}, Convection::Rho::now) == Convection::Openness::yes;
  };
  // The cells beyond the horizon reached from `seed` (marked kHorizonMark, listed in scratch),
  // through the facets that may open from the cell reached (as seal_inside()'s links) or, with
  // `both_ways`, from either side; true when a cell outside may enter them.
  auto grow = [&](Cell_handle seed, bool both_ways) {
    const std::size_t first = scratch.size();
    seed->info().bits |= kHorizonMark;
    scratch.push_back(seed);
    bool entered = false;
    for (std::size_t q = first; q < scratch.size(); ++q) {
      Cell_handle t = scratch[q];
      for (int i = 0; i < 4; ++i) {
        Cell_handle u = t->neighbor(i);
        if (u->info().bits & (kSealed | kHorizonMark)) continue;
        if (left_beyond_horizon(u, horizon_at)) {
          if (convection->openable({t, i}) == Convection::Openness::no &&
              (!both_ways || convection->openable({u, u->index(t)}) == Convection::Openness::no))
            continue;
          u->info().bits |= kHorizonMark;
          scratch.push_back(u);
        } else if (!entered) {
          entered = enters(t, i);
        }
      }
    }
    return entered;
  };
  auto seal_region = [&](std::size_t first) {
    const std::size_t before = inside.size();
    std::copy_if(scratch.begin() + first, scratch.end(), std::back_inserter(inside),
                 [&](Cell_handle c) { return !has_scaffold(c); });
    stats.sealed_behind_surface += inside.size() - before;
  };
  // First the regions linked from one side, then, in what is left, the regions linked both ways.
  // A sphere's samples are cospherical, and every facet inside it closes toward the centre (its
  // half-ball on the side of the larger cap is empty): the links from one side cut the inside
  // into regions smaller than a dent, and every sample waited (20,000-point spheres in 40 slices,
  // four samplings: 20,349 to 21,465 vertices at the peak; now 4,054 to 4,416). A dent's
  // floor is the surface, closed from both sides. The regions linked both ways, larger, are
  // entered more often: alone, they left waiting cells that a region linked from one side seals.
  // The regions left by the first pass keep their marks to its end, as the regions of one pass
  // do, so that no cell is met twice in a pass.
  std::vector<Cell_handle> left;
  for (const bool both_ways : {false, true}) {
    for (Cell_handle seed : seeds) {
      if (!left_beyond_horizon(seed, horizon_at)) continue;  // in a region met before, or in seal_inside()'s
      const std::size_t first = scratch.size();
      if (!grow(seed, both_ways) && static_cast<double>(scratch.size() - first) > dent_cells) {
        seal_region(first);
      } else if (!both_ways) {
        left.insert(left.end(), scratch.begin() + first, scratch.end());
        scratch.resize(first);
      }
    }
    for (Cell_handle c : left) c->info().bits &= ~kHorizonMark;
    left.clear();
  }
}

void StreamEngine::State::touch(Vertex_handle v) {
  std::uint8_t& f = v->info().flags;
  // A scaffolding point is never retired (it is not announced); it is looked at to be evicted.
  if (dt.is_infinite(v) || (f & (kQueued | kEvicting | kCorner)) || ((f & kRetired) && !evicting()) ||
      (v->info().scaffold && !evicting()))
    return;
  f |= kQueued;
  recheck.push_back(v);
}

void StreamEngine::State::touch_cell(Cell_handle c) {
  for (int i = 0; i < 4; ++i) touch(c->vertex(i));
}

void StreamEngine::State::touch_facet(const core::HalfFacet& h) {
  // A decision on a facet may retire the vertices of the cell behind it (an opening sweeps it);
  // when evicting, it may also free the cell in front, whose apex is then touched too.
  for (int k = 0; k < 3; ++k) touch(h.vertex(k));
  touch(h.hidden()->vertex(h.hidden()->index(h.cell)));
  if (evicting()) touch(h.cell->vertex(h.index));
}

void StreamEngine::State::after_reject(const core::HalfFacet& h) {
  touch_facet(h);
  Cell_handle hidden = h.hidden();
  const int back = hidden->index(h.cell);
  if (!convection->swept(hidden)) {
    if ((hidden->info().bits & (kSealed | Convection::kBubble)) == kSealed) emit(core::outward_facet(hidden, back), false);
    return;
  }
  if (!convection->rejected(hidden, back)) return;  // the other side decides later
  // Thin facet, now rejected from both sides: written from the side whose opposite vertex has the
  // smaller id (as in core::Convection::raw_surface).
  auto id = [&](Vertex_handle v) {
    return dt.is_infinite(v) ? std::numeric_limits<std::uint64_t>::max() : std::uint64_t(v->info().id);
  };
  const bool from_here = id(h.cell->vertex(h.index)) < id(hidden->vertex(back));
  emit(from_here ? core::outward_facet(h.cell, h.index) : core::outward_facet(hidden, back), true);
}

void StreamEngine::State::hold(const std::array<Vertex_handle, 3>& triangle, bool bubble) {
  std::array<PatchVertex, 3> vertices;
  std::array<bool, 3> announced;
  for (int k = 0; k < 3; ++k) {
    const core::Point& p = triangle[k]->point();
    vertices[k] = {triangle[k]->info().id, {p.x(), p.y(), p.z()}};
    announced[k] = (triangle[k]->info().flags & kAnnounced) != 0;
  }
  const std::uint32_t newest = std::max({triangle[0]->info().slice, triangle[1]->info().slice, triangle[2]->info().slice});
  if (bubble) {
    held.add_bubble(vertices, announced, newest);
  } else {
    held.add_thin(vertices, announced, newest);
  }
}

void StreamEngine::State::emit(const std::array<Vertex_handle, 3>& triangle, bool thin) {
  if (thin) ++stats.thin_facets;
  const std::uint32_t newest = std::max({triangle[0]->info().slice, triangle[1]->info().slice, triangle[2]->info().slice});
  if (thin && options.mode != core::SurfaceMode::raw) {
    if (holding()) hold(triangle, false);
    return;
  }
  std::array<std::uint64_t, 3> ids;
  for (int k = 0; k < 3; ++k) {
    Vertex_handle v = triangle[k];
    ids[k] = v->info().id;
    if (v->info().flags & kAnnounced) continue;
    v->info().flags |= kAnnounced;
    patch.new_vertices.push_back({ids[k], {v->point().x(), v->point().y(), v->point().z()}});
    if (holding() && held.holds(ids[k])) held.announced(ids[k]);
  }
  patch.triangles.push_back(ids);
  ++stats.triangles;
  count_lag(newest);
  if (holding()) held.add_surface(ids);
}

void StreamEngine::State::take_sheets(bool all) {
  const std::size_t min_sheet = core::min_sheet_triangles(options.thin_parts);
  const std::size_t fill_holes = options.mode == core::SurfaceMode::surface ? options.fill_holes : 0;
  const auto lag = [&](std::uint32_t arrival) { count_lag(arrival); };
  std::uint64_t kept = held.take_complete(patch, min_sheet, fill_holes, all, lag);
  // The bounded regime does not wait for a sheet's end: a sheet as long as the stream (an open
  // scan) is decided in parts of settled facets, as large as two of the smallest kept sheets.
  if (bounded() && !all) kept += held.take_settled(patch, min_sheet, fill_holes, 2 * core::kMinSheetTriangles, lag);
  stats.sheet_parts = held.settled_parts();
  stats.sheet_part_facets = held.settled_facets();
  stats.thin_kept += kept;
  stats.triangles += kept + held.bubble_sides() - stats.bubble_sides + held.hole_fillers() - stats.hole_fillers;
  stats.bubble_sides = held.bubble_sides();
  stats.hole_fillers = held.hole_fillers();
  stats.sheet_fins = held.sheet_fins();
  stats.rim_samples = held.rim_samples();
}

void StreamEngine::State::count_lag(std::uint32_t newest_arrival) {
  const std::uint64_t lag = stats.slices - newest_arrival;
  if (lag >= lags.size()) lags.resize(lag + 1, 0);
  ++lags[lag];
}

bool StreamEngine::State::decided(Cell_handle c, int i) const {
  // Facet i of a swept cell c is decided when no later step of the convection crosses, tests or
  // writes it: it is open, or lies between two infinite cells, or was rejected from c and its
  // other side is sealed or has rejected it too.
  if (convection->open(c, i)) return true;
  bool infinite_facet = false;
  for (int k = 1; k < 4; ++k) infinite_facet = infinite_facet || dt.is_infinite(c->vertex((i + k) & 3));
  if (infinite_facet) return true;
  if (!convection->rejected(c, i)) return false;
  Cell_handle n = c->neighbor(i);
  return convection->swept(n) ? convection->rejected(n, n->index(c)) : (n->info().bits & kSealed) != 0;
}

bool StreamEngine::State::blocks_retirement(Cell_handle c, Vertex_handle v) const {
  // No later triangle uses v when every cell around it is final and swept or sealed, and every
  // facet through it between a swept cell and another cell is decided.
  if (c->info().bits & kSealed) return false;  // final, or sealed as it stands (seal())
  if (!convection->final(c)) return true;
  if (!convection->swept(c)) return true;
  for (int i = 0; i < 4; ++i)
    if (c->vertex(i) != v && !decided(c, i)) return true;
  return false;
}

bool StreamEngine::State::dead(Cell_handle c) const {
  // A final cell no later step reads: swept with its four facets decided, or sealed with every
  // swept neighbour's facet toward it decided (rejected, or open: a filler of an eviction has
  // that toward the swept cells of the region it fills). A sealed cell's neighbour that may still
  // be swept reads only that the cell is sealed, which the filler standing for it after a rebuild
  // is too (and not a bubble: a bubble's neighbours are all swept); the facet between them stays,
  // its vertices being that neighbour's.
  if (!convection->final(c) && !(c->info().bits & kSealed)) return false;
  if (convection->swept(c)) {
    for (int i = 0; i < 4; ++i)
      if (!decided(c, i)) return false;
    return true;
  }
  if (!(c->info().bits & kSealed)) return false;
  for (int i = 0; i < 4; ++i) {
    Cell_handle n = c->neighbor(i);
    if (convection->swept(n) && !decided(n, n->index(c))) return false;
  }
  return true;
}

void StreamEngine::State::evict() {
  // Every cell around a vertex in `to_evict` is dead: final, or sealed before it was final
  // (seal_inside()), and no later step reads it; no later point conflicts with a final one, and
  // one that conflicts with a sealed one leaves sealed cells where a decision needs them. The Delaunay
  // triangulation of the other vertices holds every cell of the current one that avoids the
  // evicted vertices (a Delaunay cell stays Delaunay in a subset), and fills the region of their
  // cells with "fillers" that no later point conflicts with either: later points lie outside
  // that region, and the fillers of a larger set are those of the smaller one. Fillers are
  // marked final and sealed: inert, like the cells they stand for, whose facets are all decided.
  // Rebuilding (cell_archive.hpp: the cells that stay copied, the hole refilled from its own
  // vertices' triangulation, or, where the hole reaches the hull, a Delaunay construction of the
  // kept vertices) costs a pass over every cell, so it waits until the vertices that can go
  // number an eighth of those that stay: the triangulation then peaks at 1.125 times what it
  // keeps. (Twenty-eighth session, against a quarter: 1M 234 MB against 239-241 MB, 19 rebuilds
  // against 16; 4M 314 MB against 340 MB, peak 286,817 vertices against 329,812; 16M 468 MB
  // against 507 MB, 441,165 vertices against 494,186, 309 rebuilds against 225, eviction 375 s
  // against 283 s of about 1,230 s; the same triangles. Before, copying: 4M, half 208.9 s / 545 MB, a third 203.6 s
  // / 497 MB, a quarter 252.1 s / 467 MB; 1M, a third 255 MB, a quarter 245-247 MB, half 253-256
  // MB. A third is not taken: the bounded regime's forced decisions see the fillers, and knot2
  // in the dataset test then needed no forced seal. When every rebuild triangulated again, 1M:
  // as many as stay, 298 MB and 31.7 s; half, 272 MB and 35.3 s; a quarter, 263 MB and 40.6 s.)
  // Rebuilding also lays the cells out again in the spatial order of their vertices: refilling
  // the hole in place instead took half the eviction time but slowed every other step as much
  // (1M: 38.8 s either way), and held more memory.
  const std::size_t kept = dt.number_of_vertices() - to_evict.size();
  if (to_evict.size() < 64 || 8 * to_evict.size() < kept) return;
  rebuild_without_evicted();
  return_free_memory();  // the old triangulation's, not to add to a later peak
}

void StreamEngine::State::rebuild_without_evicted() {
  constexpr std::uint16_t kFiller = core::Convection::kFinal | kSealed;
  if (!CellArchive::spans_three_dimensions(dt, kEvicting)) {  // keep them: the others alone do not
    for (Vertex_handle v : to_evict) v->info().flags &= ~kEvicting;
    to_evict.clear();
    return;
  }
  StreamStats::RebuildHeap heap;
  heap.before = heap_in_use();
  auto leaving = [](Vertex_handle v) { return (v->info().flags & kEvicting) != 0; };
  if (options.pocket_ratio > 0) density.keep_leaving_neighbours(leaving);
  if (nesting()) nested_candidates.keep_leaving_neighbours(leaving, [&](Vertex_handle v) { return nested_status(v); });
  // The cells that lists name, by ticket, to find again; none may go, as the archive may free
  // some now. seal() may not have pruned `unsealed` since cells in it were swept (and may go). A
  // half-facet waiting for a rho may have opened from its other side since (a collapse): its
  // cell may be dead now, and shrink() would skip it anyway.
  unsealed.erase(std::remove_if(unsealed.begin(), unsealed.end(), [&](Cell_handle c) { return !candidate(c); }),
                 unsealed.end());
  // What is refilled after the rebuild, and the scratch lists' room from their largest use, go
  // before the refill's plan and the archive take theirs: the stream's peak is set here (4M
  // triceratops scan in 50k slices: the waiting queue held 16 MB, `unsealed` and `scratch` 8 MB
  // each, beside the plan's 40 MB).
  waiting.clear();
  core::release(refinement);
  core::release(scratch);
  unsealed.shrink_to_fit();
  convection->erase_pending_if([&](const core::HalfFacet& h) { return convection->open(h.cell, h.index); });
  for (Vertex_handle v : to_evict) {
    if (v->info().scaffold) {
      --scaffold_alive;
    } else {
      ++stats.evicted_vertices;
    }
  }
  CellArchive archive(dt, to_evict, kEvicting, kMark, kFiller, &heap);
  std::vector<std::uint32_t> unsealed_tickets;
  unsealed_tickets.reserve(unsealed.size());
  for (Cell_handle c : unsealed) unsealed_tickets.push_back(archive.name(c));
  std::vector<std::pair<std::uint32_t, std::uint32_t>> pending_tickets;  // cell, opposite vertex
  for (const core::HalfFacet& h : convection->pending_half_facets())
    pending_tickets.emplace_back(archive.name(h.cell), archive.number(h.cell->vertex(h.index)));
  ++stats.eviction_rebuilds;
  to_evict.clear();
  archive.rebuild(dt);
  stats.rebuilds_triangulated += !archive.copies();

  final_alive = 0;
  for (auto c = dt.all_cells_begin(); c != dt.all_cells_end(); ++c) {
    if (convection->final(c)) {
      ++final_alive;
    } else {
      waiting.push(future.final_threshold(dt, c), c);
    }
  }
  for (std::size_t n = 0; n < unsealed.size(); ++n) unsealed[n] = archive.named(unsealed_tickets[n]);
  std::size_t next_pending = 0;
  convection->remap_pending([&](const core::HalfFacet&) {  // in the order listed above
    const auto& [ticket, opposite] = pending_tickets[next_pending++];
    Cell_handle c = archive.named(ticket);
    return core::HalfFacet{c, c->index(archive.vertex(opposite))};
  });
  nested_candidates.forget_handles();
  for (auto v = dt.finite_vertices_begin(); v != dt.finite_vertices_end(); ++v) {
    if (v->info().scaffold && !(v->info().flags & (kCorner | kFace))) refinement.push_back(v);
    if (v->info().flags & kNestedWait) nested_candidates.add(v);
  }
  heap.after = heap_in_use();
  if (heap.largest() > stats.largest_rebuild_heap.largest()) stats.largest_rebuild_heap = heap;
}

void StreamEngine::State::release_triangulation() {
  stats.evicted_vertices += dt.number_of_vertices() - scaffold_alive;
  scaffold_alive = 0;
  to_evict.clear();
  refinement.clear();
  waiting.clear();
  dt.clear();
  return_free_memory();
}

void StreamEngine::State::evict_if_dead(Vertex_handle v) {
  std::uint8_t& f = v->info().flags;
  if (evicting() && !(f & (kEvicting | kNestedWait)) &&
      std::all_of(scratch.begin(), scratch.end(), [&](Cell_handle c) { return dead(c); })) {
    f |= kEvicting;
    to_evict.push_back(v);
  }
}

void StreamEngine::State::retire() {
  // A vertex that cannot retire keeps the cell that stopped it as its cell (CGAL's entry to its
  // star, any cell around it will do): most vertices are looked at again while that cell still
  // stops them, which the cell alone then tells.
  for (Vertex_handle v : recheck) {
      std::uint8_t& f = v->info().flags;
    f &= ~kQueued;
    const bool retiring = !v->info().scaffold && !(f & kRetired);
    if (retiring && blocks_retirement(v->cell(), v)) continue;
    scratch.clear();
    dt.incident_cells(v, std::back_inserter(scratch));
    if (retiring) {
      const auto blocker = std::find_if(scratch.begin(), scratch.end(), [&](Cell_handle c) { return blocks_retirement(c, v); });
      if (blocker != scratch.end()) {
        v->set_cell(*blocker);
        continue;
      }
      f |= kRetired;
      ++stats.retired_vertices;
      if (nesting() && !reached_before_eviction(v) &&
          std::none_of(scratch.begin(), scratch.end(), [&](Cell_handle c) { return convection->swept(c); })) {
        f |= kNestedWait;
        nested_candidates.add(v);
      }
      if (holding()) held.retired(v->info().id);
      // While held facets use it, HeldSheets sends its retirement after them.
      if ((f & kAnnounced) && !(holding() && held.holds(v->info().id))) patch.retired.push_back(v->info().id);
    }
    evict_if_dead(v);
  }
  recheck.clear();
  if (holding()) take_sheets(false);
  if (dt.number_of_vertices() > stats.peak_vertices) {
    stats.peak_vertices = dt.number_of_vertices();
    stats.peak_evictable = to_evict.size();
    stats.peak_unretired = dt.number_of_vertices() - scaffold_alive - (stats.retired_vertices - stats.evicted_vertices);
    stats.peak_scaffolding = scaffold_alive;
    count_holders();
  }
  stats.peak_cells = std::max<std::uint64_t>(stats.peak_cells, dt.number_of_cells());
}

void StreamEngine::State::count_holders() {
  // Each sample still to retire, by the first of these its cells show (blocks_retirement): a
  // cell not final yet, a final cell neither swept nor sealed, a swept cell with a facet through
  // it still undecided. Every such sample has one (retire() looks at a vertex again whenever a
  // decision around it changes), so the three add up to peak_unretired. One pass over the cells
  // marks their vertices, numbered through their archive numbers (scratch outside a rebuild).
  constexpr std::uint8_t kNotFinal = 1, kNextToScaffolding = 2, kUnswept = 4, kUndecided = 8;
  std::uint32_t count = 0;
  for (auto v = dt.finite_vertices_begin(); v != dt.finite_vertices_end(); ++v) v->info().archive_number = count++;
  std::vector<std::uint8_t> seen(count, 0);
  auto mark = [&](Vertex_handle v, std::uint8_t what) {
    if (!dt.is_infinite(v)) seen[v->info().archive_number] |= what;
  };
  for (auto c = dt.all_cells_begin(); c != dt.all_cells_end(); ++c) {
    if (c->info().bits & kSealed) continue;
    if (!convection->final(c)) {
      const std::uint8_t what = kNotFinal | (has_scaffold(c) ? kNextToScaffolding : 0);
      for (int k = 0; k < 4; ++k) mark(c->vertex(k), what);
    } else if (!convection->swept(c)) {
      for (int k = 0; k < 4; ++k) mark(c->vertex(k), kUnswept);
    } else {
      for (int i = 0; i < 4; ++i)
        if (!decided(c, i))
          for (int k = 1; k < 4; ++k) mark(c->vertex((i + k) & 3), kUndecided);
    }
  }
  const std::optional<double> horizon_at = horizon();
  StreamStats::Holders& h = stats.peak_held_by;
  h = {};
  for (auto v = dt.finite_vertices_begin(); v != dt.finite_vertices_end(); ++v) {
    if (v->info().scaffold || (v->info().flags & kRetired)) continue;
    const std::uint8_t what = seen[v->info().archive_number];
    if (what & kNotFinal) {
      ++h.cell_not_final;
      const bool scaffolding = (what & kNextToScaffolding) != 0;
      const bool behind = horizon_at && coordinate(v->point(), options.axis) < *horizon_at;
      h.scaffolding += scaffolding;
      h.behind_horizon += behind;
      h.scaffolding_behind_horizon += scaffolding && behind;
    } else if (what & kUnswept) {
      ++h.cell_unswept;
    } else if (what & kUndecided) {
      ++h.facet_undecided;
    }  // else retire() missed a change around it (a bug): the three then fall short of unretired
  }
}

NestedCandidates::Status StreamEngine::State::nested_status(Vertex_handle v) {
  // Reached: a swept cell has it (as core::nested_points says), or had it: a triangle written
  // with it is a swept cell's facet (reached_before_eviction()); unreached for good once retired.
  if (reached_before_eviction(v)) return NestedCandidates::Status::reached;
  scratch.clear();
  dt.incident_cells(v, std::back_inserter(scratch));
  if (std::any_of(scratch.begin(), scratch.end(), [&](Cell_handle c) { return convection->swept(c); }))
    return NestedCandidates::Status::reached;
  return (v->info().flags & kRetired) ? NestedCandidates::Status::unreached : NestedCandidates::Status::unknown;
}

void StreamEngine::State::decide_nested() {
  nested_candidates.decide([&](Vertex_handle v) { return nested_status(v); },
                           [&](Vertex_handle v, bool handed_on) {
                             v->info().flags &= ~kNestedWait;
                             scratch.clear();
                             dt.incident_cells(v, std::back_inserter(scratch));
                             evict_if_dead(v);
                             if (!handed_on) return;
                             const core::Point& p = v->point();
                             to_hand_on.emplace_back(v->info().id, core::Vec3{p.x(), p.y(), p.z()});
                             nested_arrival.emplace(v->info().id, v->info().slice);
                             ++stats.nested_points;
                           });
}

void StreamEngine::State::feed_nested(bool last) {
  if (!nested) {
    if (to_hand_on.empty()) return;
    StreamOptions o = options;
    --o.nested_passes;
    nested = std::make_unique<StreamEngine>(o);
    nested->state_->nested_pass = true;
  }
  // The promise to the next pass: every point it will still get is a sample not retired yet, one
  // waiting for its test, or a later point. In id order, so that the pass does not depend on the
  // order the tests came in.
  double promise = last ? std::max(nested_bound, coordinate(options.bounds.max, options.axis)) : bound;
  if (!last)
    for (auto v = dt.finite_vertices_begin(); v != dt.finite_vertices_end(); ++v)
      if ((!v->info().scaffold && !(v->info().flags & kRetired)) || (v->info().flags & kNestedWait))
        promise = std::min(promise, coordinate(v->point(), options.axis));
  nested_bound = promise;
  std::sort(to_hand_on.begin(), to_hand_on.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<core::Vec3> points;
  std::vector<std::uint32_t> ids;
  for (const auto& [id, p] : to_hand_on) {
    ids.push_back(id);
    points.push_back(p);
  }
  to_hand_on.clear();
  auto join = [&](Patch&& p) {
    nested_floor = p.announce_floor;
    patch.new_vertices.insert(patch.new_vertices.end(), p.new_vertices.begin(), p.new_vertices.end());
    for (std::array<std::uint64_t, 3> t : p.triangles) {
      std::swap(t[1], t[2]);  // the next pass's surfaces face the other way (twice over: as they were)
      count_lag(std::max({nested_arrival.at(t[0]), nested_arrival.at(t[1]), nested_arrival.at(t[2])}));
      patch.triangles.push_back(t);
    }
    for (std::uint64_t id : p.retired) {
      patch.retired.push_back(id);
      nested_arrival.erase(id);
    }
  };
  join(nested->add_slice(points, promise, &ids));
  if (last) join(nested->finish());
}

double StreamEngine::State::announce_floor() const {
  // What may still be announced: a sample neither announced nor retired, one retired unreached
  // that a nested pass may take (kNestedWait), a held sheet's vertex, the next pass's.
  double floor = std::numeric_limits<double>::infinity();
  if (finished) return floor;
  for (auto v = dt.finite_vertices_begin(); v != dt.finite_vertices_end(); ++v) {
    const std::uint8_t f = v->info().flags;
    if (v->info().scaffold || (f & kAnnounced) || ((f & kRetired) && !(f & kNestedWait))) continue;
    floor = std::min(floor, coordinate(v->point(), options.axis));
  }
  if (holding()) floor = std::min(floor, held.lowest_unannounced(options.axis));
  if (nested) floor = std::min(floor, nested_floor);
  return floor;
}

Patch StreamEngine::State::take_patch() {
  patch.slices = stats.slices;
  if (options.announce_floor) patch.announce_floor = announce_floor();
  Patch out = std::move(patch);
  patch = Patch{};
  return out;
}

StreamEngine::StreamEngine(const StreamOptions& options) : state_(std::make_unique<State>(options)) {
  const Box& b = options.bounds;
  if (!finite(b.min) || !finite(b.max) || b.min.x > b.max.x || b.min.y > b.max.y || b.min.z > b.max.z)
    throw core::InvalidInput("the bounding box " + describe(b.min) + " - " + describe(b.max) + " is not a finite box");
  if (!(options.pocket_ratio >= 0) || !std::isfinite(options.pocket_ratio))
    throw core::InvalidInput("pocket ratio must be a finite number >= 0");
  if (options.pocket_k < 1 || options.pocket_k > 64) throw core::InvalidInput("pocket k must be in [1, 64]");
  if (!(options.horizon_depth >= 0 && options.horizon_depth <= 1))
    throw core::InvalidInput("the horizon depth must be a fraction of the box's diagonal in [0, 1]");
}

StreamEngine::~StreamEngine() = default;

Patch StreamEngine::add_slice(const std::vector<core::Vec3>& points, double next_lower_bound,
                              const std::vector<std::uint32_t>* ids) {
  State& s = *state_;
  s.validate(points, next_lower_bound, ids);
  timed(s.stats.seconds.eviction, [&] { s.evict(); });
  if (s.bounded()) timed(s.stats.seconds.scaffold_removal, [&] { s.remove_scaffold_above(); });
  const std::size_t known = s.created.size();
  timed(s.stats.seconds.insertion, [&] {
    s.stats.duplicates_merged +=
        core::insert_points(s.dt, points, ids, static_cast<std::uint32_t>(s.stats.points), &s.created, {},
                            s.bounded() && s.convection ? &s : nullptr);
  });
  s.stats.points += points.size();
  ++s.stats.slices;
  // The noise against the spacing, on the first slices' samples (the same figures everywhere
  // along a scan): measured once they number kNoiseSamples, or at the end.
  if (s.stats.noise.samples == 0 && s.dt.dimension() == 3 && s.dt.number_of_vertices() >= kNoiseSamples)
    s.stats.noise = core::estimate_noise(s.dt);
  const std::vector<Vertex_handle> fresh(s.created.begin() + known, s.created.end());
  for (Vertex_handle v : fresh) v->info().slice = s.slice_number();
  if (s.bounded() && s.dt.dimension() == 3) s.measure_spacing(fresh);
  if (s.bounded()) timed(s.stats.seconds.insertion, [&] { s.insert_face_points(next_lower_bound); });
  s.bound = next_lower_bound;
  s.future.raise(next_lower_bound);
  s.recent_bounds.push_back(next_lower_bound);
  if (s.recent_bounds.size() > s.options.max_lag + 1) s.recent_bounds.pop_front();
  s.density.next_slice(fresh, next_lower_bound);
  s.advance();
  if (s.nesting()) s.feed_nested(false);
  return s.take_patch();
}

Patch StreamEngine::finish() {
  State& s = *state_;
  if (s.finished) throw SliceError("the stream is already finished");
  if (s.nested_pass && s.dt.dimension() < 3) {  // too few points for a surface: none, as in-core
    s.finished = true;
    ++s.stats.slices;
    return s.take_patch();
  }
  core::require_dimension_3(s.dt);
  if (s.stats.noise.samples == 0) s.stats.noise = core::estimate_noise(s.dt);
  s.finished = true;
  ++s.stats.slices;
  s.future.close();
  s.density.next_slice();
  s.advance();
  const std::uint64_t unretired =
      s.dt.number_of_vertices() - s.scaffold_alive + s.stats.evicted_vertices - s.stats.retired_vertices;
  if (!s.waiting.empty() || unretired != 0 || !s.unsealed.empty() || s.convection->pending() != 0 ||
      !s.nested_candidates.waiting().empty())
    throw std::logic_error("stream finished with undecided cells or vertices: waiting " + std::to_string(s.waiting.size()) +
                           ", unretired " + std::to_string(unretired) + ", unsealed " +
                           std::to_string(s.unsealed.size()) + ", pending " + std::to_string(s.convection->pending()) +
                           ", nested candidates " + std::to_string(s.nested_candidates.waiting().size()));
  if (s.evicting() && !s.nesting()) s.release_triangulation();  // a nested pass reads its vertices
  if (s.holding()) s.take_sheets(true);
  if (s.nesting()) s.feed_nested(true);
  return s.take_patch();
}

StreamStats StreamEngine::stats() const {
  StreamStats out = state_->stats;
  out.vertices = state_->dt.number_of_vertices() - state_->scaffold_alive;
  out.scaffold_points = state_->scaffold_alive;
  out.rho_distances_kept = state_->density.kept_distances();
  out.rho_window_answers = state_->density.window_answers();
  out.rho_walks = state_->density.walks();
  out.forced_decisions = state_->convection ? state_->convection->counts().scaffold_tests : 0;
  out.pending_half_facets = state_->convection ? state_->convection->pending() : 0;
  out.unsealed_cells = state_->unsealed.size();
  out.sample_spacing = state_->spacing.count ? state_->spacing.mean() : 0;
  // The median and the largest emission lag.
  const std::vector<std::uint64_t>& lags = state_->lags;
  const std::uint64_t counted = std::accumulate(lags.begin(), lags.end(), std::uint64_t{0});
  std::uint64_t below = 0;
  for (std::size_t k = 0; k < lags.size(); ++k) {
    if (lags[k] == 0) continue;
    out.lag_max = k;
    if (2 * below < counted && 2 * (below + lags[k]) >= counted) out.lag_median = k;
    below += lags[k];
  }
  const State& s = *state_;
  if (s.nested) {
    const StreamStats n = s.nested->stats();
    out.triangles += n.triangles;
    out.bubble_triangles += n.bubble_triangles;
    out.bubble_sides += n.bubble_sides;
    out.hole_fillers += n.hole_fillers;
    out.sheet_fins += n.sheet_fins;
    out.sheet_parts += n.sheet_parts;
    out.sheet_part_facets += n.sheet_part_facets;
    out.rim_samples += n.rim_samples;
    out.thin_kept += n.thin_kept;
    out.nested_passes += n.nested_passes + (s.nested->state_->convection ? 1 : 0);
    out.nested_points += n.nested_points;
    out.memory_bytes += n.memory_bytes;
  }
  out.memory_bytes += s.dt.tds().cells().capacity() * sizeof(core::Delaunay::Cell) +
                     s.dt.tds().vertices().capacity() * sizeof(core::Delaunay::Vertex) +
                     s.waiting.capacity_bytes() +
                     (s.unsealed.capacity() + s.scratch.capacity()) * sizeof(Cell_handle) +
                     (s.created.capacity() + s.recheck.capacity()) * sizeof(Vertex_handle);
  return out;
}

}  // namespace convect::streaming
