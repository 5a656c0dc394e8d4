#pragma once
// The in-core reconstruction: points in, triangle mesh out (the free-function level of the API;
// the streaming engine drives the same Convection class slice by slice).
#include <cstdint>
#include <vector>

#include "convect/core/bubbles.hpp"
#include "convect/core/geometry_types.hpp"
#include "convect/core/noise_estimate.hpp"
#include "convect/core/hole_filling.hpp"
#include "convect/core/thin_parts.hpp"
#include "convect/core/progress.hpp"

namespace convect::core {

/// The default A of the density rule (paper 000 section 3.5, on the largest rho of a facet's
/// vertices), chosen by measurement on scans of the shared models: 2 to 8 gives the topology of
/// the noise-free 100k and 1M scans, and 8 leaves lids on the noisy 100k scans that 5 does not
/// (3 does better still there and on the sparse shared files: README "Pockets").
constexpr double kDefaultPocketRatio = 5;

/// What `reconstruct` produces.
enum class SurfaceMode {
  /// Exactly the raw SHRINK result of paper 000 section 3.2 (see convection.hpp), thin facets
  /// included.
  raw,
  /// The default: the raw result without its thin facets, or (option thin_parts) with what the
  /// convection on thin parts keeps of them (thin_parts.hpp; the paper's section 3.2), without its
  /// bubbles (bubbles.hpp), with the vertices and edges where the surface touches itself split
  /// (split_non_manifold), per-vertex normals from the surface (vertex_normals), and (option
  /// nested) the surfaces nested inside it (nested_passes.hpp). Not yet guaranteed closed.
  surface,
};

/// What the default surface does with thin facets (thin_parts.hpp).
enum class ThinParts {
  /// `--closed`: drops them all: the input samples closed surfaces (the paper's SHRINK with
  /// removal of thin parts, for volumes).
  drop,
  /// `--open`: runs the convection on thin parts and keeps what survives, oriented consistently
  /// sheet by sheet: surfaces with boundaries.
  convect,
  /// The default: as convect, then keeps only the sheets of at least kMinSheetTriangles facets
  /// (keep_large_sheets in thin_parts.hpp): a volume's slivers go, a surface with boundaries
  /// stays.
  automatic,
};

/// The smallest sheet `thin_parts` keeps (0: every sheet).
inline std::size_t min_sheet_triangles(ThinParts thin_parts) {
  return thin_parts == ThinParts::automatic ? kMinSheetTriangles : 0;
}

struct ReconstructionOptions {
  SurfaceMode mode = SurfaceMode::surface;
  /// A of the density rule (section 3.5); 0 disables it.
  double pocket_ratio = kDefaultPocketRatio;
  /// k of rho(v).
  int pocket_k = 4;
  /// Surface mode: unswept regions of at most this many cells are bubbles, dropped (bubbles.hpp);
  /// 0 keeps them.
  std::size_t bubble_cells = kDefaultBubbleCells;
  /// Default surface: the largest hole of a kept sheet filled, in edges (hole_filling.hpp; 0: none).
  std::size_t fill_holes = kDefaultFilledHoleEdges;
  /// Surface mode: repeat SHRINK on the points each pass leaves unreached (nested_passes.hpp).
  /// Off by default: on inputs with pockets it finds their insides as cavities.
  bool nested = false;
  ThinParts thin_parts = ThinParts::automatic;
  /// Surface mode, thin facets dropped (drop, or automatic's small sheets): write the thin facets
  /// that plug a tunnel thinner than the sampling on both sides (tunnel_plugs.hpp). In-core only
  /// for now, so off by default (the streamed default surface equals the in-core one).
  bool plug_tunnels = false;
  /// Surface mode: each output vertex moved onto the plane of its this many nearest samples within
  /// smoothing_radius where no triangle can turn over (surface_smoothing.hpp), for noise thicker
  /// than the sampling; 0: the samples' own positions.
  int smoothing_neighbours = 0;
  double smoothing_radius = 0;
  ProgressCallback progress;
};

/// Figures of one run; times in seconds.
struct ReconstructionStats {
  std::uint64_t input_points = 0;
  std::uint64_t duplicates_merged = 0;
  std::uint64_t vertices = 0;        // distinct points in the triangulation
  std::uint64_t finite_cells = 0;
  std::uint64_t swept_cells = 0;
  std::uint64_t collapses = 0;
  std::uint64_t triangles = 0;
  std::uint64_t thin_facets = 0;     // thin facets of the raw results (all passes)
  std::uint64_t bubble_triangles = 0;  // facets of bubbles (surface mode), dropped but bubble_sides
  std::uint64_t bubble_sides = 0;      // of them, written where they fill a kept sheet's hole
  std::uint64_t sheet_fins = 0;        // kept thin facets dropped as fins of a sheet (drop_sheet_fins)
  std::uint64_t rim_samples = 0;       // thin facets kept again for a rim sample (restore_rim_samples)
  std::uint64_t hole_fillers = 0;      // triangles closing small holes of kept sheets (fill_holes)
  NoiseEstimate noise;                 // the noise against the sample spacing (noise_estimate.hpp)
  std::uint64_t thin_kept = 0;         // thin facets kept by the convection on thin parts
  std::uint64_t nested_passes = 0;     // SHRINK passes on unreached points (surface mode)
  std::uint64_t tunnel_plugs = 0;      // thin facets written on both sides (plug_tunnels)
  std::uint64_t split_vertices = 0;  // copies made by the manifold split (surface mode)
  std::uint64_t paired_edges = 0;    // edges of 3+ triangles whose sheets the split paired
  std::uint64_t untangled_edges = 0; // of those, paired another way to pass their fans fewer times
  std::uint64_t smoothed_vertices = 0;  // vertices moved by the smoothing (smoothing_neighbours)
  std::uint64_t smoothing_held = 0;     // vertices it left in place: their move could turn a triangle over
  double delaunay_seconds = 0;  // the triangulation's, without feed_wait_seconds
  /// reconstruct(feed): the time the triangulation waited for the feed's points (and their rho).
  double feed_wait_seconds = 0;
  double convection_seconds = 0;
  double extraction_seconds = 0;
};

struct Reconstruction {
  /// Output vertices are the input points used by some triangle, in input order, then the
  /// copies the manifold split made (surface mode).
  Mesh mesh;
  /// For each output vertex, the index of its point in the input (reconstruct(feed): in the
  /// points taken in the order of their input positions).
  std::vector<std::uint32_t> input_index;
  /// The smoothing's k (ReconstructionOptions::smoothing_neighbours) in surface mode, else 0.
  int smoothing_neighbours = 0;
  ReconstructionStats stats;
};

/// Reconstructs a surface from `points` (non-finite coordinates and fewer than four affinely
/// independent distinct points throw InvalidInput; duplicates are merged and counted).
Reconstruction reconstruct(const std::vector<Vec3>& points, const ReconstructionOptions& options);

/// Points that arrive a batch at a time, each with its position in the input (distinct; any
/// order): the denoised or thinned points of a file, made while the first ones are triangulated.
class PointFeed {
 public:
  virtual ~PointFeed() = default;
  /// Replaces `points` and `positions` with the next batch; false when none is left.
  virtual bool next(std::vector<Vec3>& points, std::vector<std::uint32_t>& positions) = 0;
  /// How many points the feed expects to give, for the progress (0: unknown); asked once, before
  /// the first next().
  virtual std::uint64_t expected_points() const { return 0; }
};

/// reconstruct() of the points `feed` gives, taken in the order of their input positions: the
/// same result as reconstruct(points) of that vector. The feed runs on another thread (next()
/// is called there, never at once with options.progress) while this one triangulates each batch
/// as it comes; that thread then finds rho. An exception of the feed is rethrown here.
Reconstruction reconstruct(PointFeed& feed, const ReconstructionOptions& options);

}  // namespace convect::core
