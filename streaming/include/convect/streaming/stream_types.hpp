#pragma once
// What goes into and comes out of a stream (paper 001 section 3.2): slices of points with a
// promise on the sweep coordinate, and patches of certain triangles.
#include <algorithm>
#include <array>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "convect/core/error.hpp"
#include "convect/core/geometry_types.hpp"
#include "convect/core/reconstruct.hpp"

namespace convect::streaming {

enum class Axis { x = 0, y = 1, z = 2 };

/// The coordinate of `p` along `a`.
inline double coordinate(const core::Vec3& p, Axis a) { return a == Axis::x ? p.x : a == Axis::y ? p.y : p.z; }


/// A closed axis-aligned box.
struct Box {
  core::Vec3 min, max;
};

/// Whether `p` lies in `b` (its faces included).
inline bool inside(const core::Vec3& p, const Box& b) {
  return p.x >= b.min.x && p.y >= b.min.y && p.z >= b.min.z && p.x <= b.max.x && p.y <= b.max.y && p.z <= b.max.z;
}

/// The default horizon of the bounded regime, in slices (chosen by measurement: README "Bounded
/// regime").
constexpr unsigned kDefaultMaxLag = 2;
/// The bounded regime's horizon depth: 0.5% of the box's diagonal, but at most kHorizonSpacings
/// and at least kHorizonLeastSpacings sample spacings (README "Bounded regime"). The room the
/// cells behind the horizon need to become final, and the clearance refinement keeps from the
/// samples, scale with the spacing; beyond 27 spacings a deeper horizon only holds more samples
/// in front of it (the 16M triceratops scan in 50k slices: 657,751 vertices at 54 spacings,
/// 491,770 at 27, 566,867 at 14; the 4M scan in 12,500-point slices, as thin: 200,260 at 27,
/// 215,594 at 14). The diagonal's share keeps a sparse input's horizon a few slices deep.
constexpr double kHorizonDiagonalShare = 0.005;
constexpr double kHorizonSpacings = 27;
constexpr double kHorizonLeastSpacings = 10;
/// The bounded regime's face scaffolding (README "Face scaffolding"; streaming/src/scaffolding.hpp,
/// face_points): a grid this share of the box's diagonal apart, half the scaffolding margin
/// outside the box, inserted only where that half margin is at least
/// StreamOptions::face_least_spacings sample spacings and the box's extents across the sweep are
/// at least kFaceLeastCells grid spacings (around a capsule 1,000 times longer than wide the band
/// held 830 vertices with it, 645 without, fortieth session). The least spacings: by default kFaceLeastSpacings,
/// where the grid pays (the triceratops scans: at 1M, 13.5 spacings, 46.2 s and lag max 13 with
/// it against 37.0 s and 6 without, fortieth session; at 16M, 54 spacings, 392 MB against 420 MB;
/// at 100M, 138, the band flat where it grew tenfold without); never below kFaceSafeSpacings
/// (closer, it changes the surface: the shared shark's 4,000-point scan differed from in-core by
/// 49% of its triangles).
constexpr double kFaceSpacing = 0.01;
constexpr double kFaceLeastSpacings = 32;
constexpr double kFaceSafeSpacings = 8;
constexpr double kFaceLeastCells = 4;
/// `--horizon-depth`: a least depth besides, as a fraction of the box's diagonal (until the
/// twenty-sixth session it replaced the 0.5%, which was its default). By default 0.2%, which
/// only scans denser than 13,500 spacings a diagonal reach (27 spacings less than 0.2%): there
/// the 27 spacings left refinement so little room that it filled the space behind a face across
/// the sweep with scaffolding (the 100M triceratops scan: 444,146 scaffolding vertices and
/// 426 MB at slice 230, rising; README "Horizon depth", forty-third session). The 16M scan
/// (10,900 spacings a diagonal) and sparser ones keep their 27.
constexpr double kDefaultHorizonDepth = 0.002;

/// Everything a stream is opened with.
struct StreamOptions {
  /// No point of the stream lies outside this box.
  Box bounds;
  /// The coordinate along which points arrive in non-decreasing order, slice by slice.
  Axis axis = Axis::z;
  core::SurfaceMode mode = core::SurfaceMode::surface;
  double pocket_ratio = core::kDefaultPocketRatio;
  int pocket_k = 4;
  /// Surface mode: what becomes of thin facets (unless ThinParts::drop, `--closed`, each sheet
  /// decided once complete, see held_sheets.hpp).
  core::ThinParts thin_parts = core::ThinParts::automatic;
  /// Surface mode: the largest bubble in cells (core/bubbles.hpp); 0 keeps bubbles.
  std::size_t bubble_cells = core::kDefaultBubbleCells;
  /// Default surface: the largest hole of a kept sheet filled, in edges (core/hole_filling.hpp).
  std::size_t fill_holes = core::kDefaultFilledHoleEdges;
  /// Free the vertices and cells no pending decision can reach (see README "Eviction") in the
  /// exact regime too: it saves memory at a cost in time that the exact regime, where a closed
  /// object stays until its end, does not repay yet. The bounded regime always evicts.
  bool evict = false;
  /// 0: the exact regime, where a decision waits as long as it must. N > 0: the bounded regime,
  /// where a decision still waiting N slices after the region it lies in was loaded is forced by
  /// refinement with scaffolding points or by sealing (see README "Bounded regime").
  unsigned max_lag = kDefaultMaxLag;
  /// Bounded regime: the horizon lies at least this fraction of the box's diagonal behind the
  /// current bound, besides its own depth (kHorizonDiagonalShare), however thin the slices. In [0, 1].
  double horizon_depth = kDefaultHorizonDepth;
  /// Bounded regime: refine with scaffolding points; false leaves forced sealing alone (to
  /// measure what refinement buys, README "Bounded regime").
  bool refine = true;
  /// Bounded regime, with refinement: scaffolding on the faces of the box, in the slab each
  /// slice loads (kFaceSpacing); false to measure what it buys (README "Face scaffolding").
  bool face_scaffolding = true;
  /// ... only where half the scaffolding margin is at least this many sample spacings (at
  /// least kFaceSafeSpacings).
  double face_least_spacings = kFaceLeastSpacings;
  /// Surface mode: how many more SHRINK passes run on the points each pass leaves unreached, the
  /// surfaces nested inside (core/nested_passes.hpp; `--nested` asks for
  /// core::kMaxNestedPasses). Each pass is a stream of its own, fed the unreached points as
  /// they are decided; its triangles come in the same patches, reversed on odd passes.
  unsigned nested_passes = 0;
  /// Give each patch its announce_floor (a look at every vertex held, once a slice): for a
  /// writer that smooths the surface (core/surface_smoothing.hpp), to know which samples it may
  /// forget.
  bool announce_floor = false;
};

/// A vertex announced by a patch: its id is the index of its point in the stream (the first
/// occurrence when the point was repeated).
struct PatchVertex {
  std::uint64_t id;
  core::Vec3 position;
};

/// Triangles that are certain: no later point can change them. Nothing emitted is retracted.
struct Patch {
  /// The number of slices received when this patch was completed (finish() counts as one).
  std::uint64_t slices = 0;
  /// Vertices used by this patch's triangles and by no earlier patch.
  std::vector<PatchVertex> new_vertices;
  /// Oriented triangles (normal by the right-hand rule, pointing out of the object) as vertex ids.
  std::vector<std::array<std::uint64_t, 3>> triangles;
  /// The bounded regime writes a long sheet in parts (held_sheets.hpp), its orientation known
  /// once it is complete: triangle i belongs to sheet triangle_sheets[i] (0: none; the triangles
  /// past the end of this list to none), and the sheets in turned_sheets, complete now, face the
  /// other way: every triangle of theirs, in this patch and earlier ones, is to be reversed.
  std::vector<std::uint32_t> triangle_sheets;
  std::vector<std::uint32_t> turned_sheets;
  /// Ids of announced vertices that no later triangle will use.
  std::vector<std::uint64_t> retired;
  /// With StreamOptions::announce_floor: no later patch announces a vertex whose sweep
  /// coordinate lies below this (infinity after the last; minus infinity when not asked for).
  double announce_floor = -std::numeric_limits<double>::infinity();
};

/// A slice the stream refuses; the stream stays usable, as if the slice had not been sent.
class SliceError : public core::Error {
 public:
  using core::Error::Error;
};

/// Figures of a stream so far.
struct StreamStats {
  std::uint64_t slices = 0;
  std::uint64_t points = 0;              // accepted points, duplicates included
  std::uint64_t duplicates_merged = 0;
  std::uint64_t vertices = 0;            // in the triangulation now
  std::uint64_t final_cells = 0;         // cells marked final so far
  std::uint64_t pending_half_facets = 0; // waiting for a final cell or rho
  std::uint64_t unsealed_cells = 0;      // final, unswept, not yet known never to be swept (exact
                                         // regime: an upper bound between two sealing searches)
  std::uint64_t triangles = 0;           // emitted
  std::uint64_t thin_facets = 0;         // emitted thin facets (raw mode)
  std::uint64_t bubble_triangles = 0;    // facets of bubbles (surface mode), dropped but bubble_sides
  std::uint64_t bubble_sides = 0;        // of them, written where they fill a kept sheet's hole
  std::uint64_t sheet_fins = 0;          // kept thin facets dropped as fins of a sheet (drop_sheet_fins)
  std::uint64_t rim_samples = 0;         // thin facets kept again for a rim sample (restore_rim_samples)
  std::uint64_t hole_fillers = 0;        // triangles closing small holes of kept sheets (fill_holes)
  std::uint64_t sheet_parts = 0;         // bounded regime: parts of sheets decided before the sheet
                                         // was complete (held_sheets.hpp, take_settled)
  std::uint64_t sheet_part_facets = 0;   // the thin facets of those parts, kept or not
  core::NoiseEstimate noise;             // on the first kNoiseSamples samples (noise_estimate.hpp)
  std::uint64_t thin_kept = 0;           // thin facets kept by the convection on thin parts (--open)
  std::uint64_t retired_vertices = 0;
  std::uint64_t evicted_vertices = 0;    // removed from the triangulation, their cells freed
  std::uint64_t eviction_rebuilds = 0;   // rebuilds that removed them (cell_archive.hpp)
  std::uint64_t rebuilds_triangulated = 0;  // of them, triangulating the kept vertices again (the hole reached the hull)
  std::uint64_t rho_distances_kept = 0;  // distances to evicted points kept for a rho not final yet
  std::uint64_t rho_window_answers = 0;  // rho searches the window of the last slices answered
  std::uint64_t rho_walks = 0;           // rho searches that walked the triangulation
  double sample_spacing = 0;             // bounded regime: mean distance from a new sample to its
                                         // nearest (up to 64 a slice; sets the horizon's depth)
  std::uint64_t peak_vertices = 0;       // most vertices held at once (after a slice)
  /// At that peak: the vertices (scaffolding too) whose cells are all done, waiting for the next
  /// eviction rebuild (it waits until they number an eighth of those that stay), and the samples
  /// still to retire.
  std::uint64_t peak_evictable = 0;
  std::uint64_t peak_unretired = 0;
  std::uint64_t peak_scaffolding = 0;  // scaffolding points in the triangulation then (corners too)
  /// The samples still to retire at that peak, by what keeps them (each counted once, by the first
  /// that applies): a cell around them neither final nor sealed (of those, `scaffolding`: how
  /// many have such a cell with a scaffolding vertex, `behind_horizon`: how many lie behind
  /// the bounded regime's horizon, loaded at least max_lag slices before, and
  /// `scaffolding_behind_horizon`: how many are both), a final cell around
  /// them neither swept nor sealed, or else a facet through them between a swept cell and another
  /// still undecided. Counted at each new peak (in seconds.retirement).
  struct Holders {
    std::uint64_t cell_not_final = 0;
    std::uint64_t scaffolding = 0;
    std::uint64_t behind_horizon = 0;
    std::uint64_t scaffolding_behind_horizon = 0;
    std::uint64_t cell_unswept = 0;
    std::uint64_t facet_undecided = 0;
  } peak_held_by;
  std::uint64_t memory_bytes = 0;        // estimated: the triangulation's storage and the queues
  /// The heap in use (glibc's mallinfo2: the allocator's blocks in use and those it mapped
  /// apart; 0 elsewhere) at each stage of one eviction rebuild (cell_archive.hpp): the one whose
  /// largest stage was the largest of the stream, where a stream's peak memory usually lies.
  struct RebuildHeap {
    std::uint64_t before = 0;    // at the rebuild's start
    std::uint64_t archived = 0;  // the old triangulation and the archive
    std::uint64_t cleared = 0;   // the old cells freed, the archive kept
    std::uint64_t planned = 0;   // the refill's plan at its largest (its local triangulation)
    std::uint64_t rebuilt = 0;   // the new cells and the archive
    std::uint64_t after = 0;     // at the rebuild's end
    std::uint64_t largest() const { return std::max({before, archived, cleared, planned, rebuilt, after}); }
  } largest_rebuild_heap;
  std::uint64_t peak_cells = 0;          // most cells held at once (after a slice), infinite ones included
  /// Emission lag of the triangles so far: the slices from the one that brought a triangle's
  /// newest vertex to the one whose patch holds it (finish() counts as a slice), median and max.
  std::uint64_t lag_median = 0;
  std::uint64_t lag_max = 0;
  // Bounded regime.
  std::uint64_t scaffold_points = 0;     // in the triangulation now, the box corners included
  std::uint64_t scaffold_inserted = 0;   // refinement points inserted so far
  std::uint64_t scaffold_removed = 0;    // refinement points above the bound, removed before a slice
  std::uint64_t scaffold_refills_refused = 0;  // removals one by one: the refill was not possible (HoleRefill::possible)
  std::uint64_t refinement_refused = 0;  // cells not refined: their refinement point was too close
                                         // to a point, or would undo a decision
  std::uint64_t face_scaffold_inserted = 0;  // face scaffolding points inserted so far (kFaceSpacing)
  std::uint64_t face_scaffold_refused = 0;   // face scaffolding points left out: they would destroy a
                                             // cell with fewer than two scaffolding vertices, a
                                             // final or a sealed one
  std::uint64_t forced_decisions = 0;    // half-facet tests that met a scaffolding point (those of
                                         // the sealing search included)
  std::uint64_t forced_seals = 0;        // cells sealed because only cells beyond the horizon
                                         // could still open them (those below included)
  std::uint64_t sealed_unfinished = 0;   // of those, the inside's cells sealed before they were final
  std::uint64_t sealed_behind_surface = 0;  // of those, the cells of an inside no sealed cell
                                            // touched, found from the surface
  std::uint64_t sealed_past_old_scaffolding = 0;  // of those, the cells of a region whose
                                                  // refinement points all came more than
                                                  // max_lag slices before
  std::uint64_t resealed = 0;            // cells sealed where a later point destroyed a sealed cell
  // Nested passes (StreamOptions::nested_passes); `triangles`, `bubble_triangles` and
  // `thin_kept` count theirs too.
  std::uint64_t nested_passes = 0;       // passes whose points spanned three dimensions so far
  std::uint64_t nested_points = 0;       // points handed on to a nested pass
  /// Where the engine's time went, in seconds (steady clock, summed over the slices).
  struct Seconds {
    double insertion = 0;   // Delaunay insertion of the slices' points
    double convection = 0;  // new cells, finality, SHRINK
    double refinement = 0;  // scaffolding points in (bounded regime)
    double scaffold_removal = 0;  // scaffolding above the bound out, before each slice
    double sealing = 0;     // the sealing search
    double retirement = 0;  // retiring vertices, finding those to evict
    double eviction = 0;    // rebuilding the triangulation without the evicted vertices
  } seconds;
};

}  // namespace convect::streaming
