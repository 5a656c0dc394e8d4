#pragma once
// A point file cut into the slices a scanner would send (paper 001 section 3.2): read in
// batches, in sweep order (the file itself when it is sorted, its out-of-core sort otherwise),
// with the promise each slice makes about the points after it. Shared by `convect --stream`
// and `convect-replay`, so that both send the same slices.
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "convect/core/point_reader.hpp"
#include "convect/core/progress.hpp"
#include "convect/streaming/automatic_spacing.hpp"
#include "convect/streaming/stream_types.hpp"

namespace convect::streaming {

struct SliceSourceOptions {
  std::string input;
  std::optional<core::PointFormat> input_format;
  Axis axis = Axis::z;
  /// Points per slice (used when slice_thickness is 0).
  std::uint64_t slice_points = 50000;
  /// When > 0, slices are bands of this thickness along the axis instead.
  double slice_thickness = 0;
  /// The bounding box (grown by the denoising radius when denoising); when absent, a first pass over the file computes it and checks whether
  /// the file is sorted along the axis. A given box means the file is taken as sorted.
  std::optional<Box> bounds;
  /// Where an unsorted file is sorted out of core, and how much memory a sorted run may take.
  std::string tmp_dir;
  std::uint64_t memory_limit_bytes = std::uint64_t{1} << 30;
  /// When > 0, a point closer than this to a point already sent is dropped (paper 001,
  /// introduction: simplification while streaming); memory follows a band of this width.
  double min_spacing = 0;
  /// Instead of min_spacing (which must then be 0): the spacing automatic_spacing() decides on
  /// the first points along the axis, read ahead before the first slice.
  bool automatic_spacing = false;
  /// When > 0, each point moves to the least-squares plane of its this many nearest points
  /// within kDenoiseRadiusSpacings sample spacings (measured on the first points along the axis),
  /// unless they spread more than kDenoiseSpreadDeviations noise deviations from it, before it
  /// is sent, and the automatic spacing keeps every point (plane_projection.hpp); 0: never;
  /// absent: as the automatic spacing decides (none without it).
  std::optional<int> denoise_neighbours;
  /// The denoising's threads, 1 or 2: 1 where the caller's own thread runs beside the source's.
  int denoise_threads = 2;
};

/// The denoising planes take their neighbours within this many sample spacings: 24 neighbours
/// lie within about 3 on a surface.
inline constexpr double kDenoiseRadiusSpacings = 5;
/// A point stays where its neighbours spread more than this many noise deviations (measured on
/// the first points) from their plane (plane_projection.hpp): 1.5 keeps the 30k triceratops
/// scan's horns at 0.2% noise, 1.75 lets one go (README "Denoising").
inline constexpr double kDenoiseSpreadDeviations = 1.5;

/// One slice: its points, their ids (positions in the file, given only when the file was
/// sorted or points are dropped: otherwise the stream position is the file position), and the
/// promise that no later point lies below `next_lower_bound` along the axis.
struct Slice {
  std::vector<core::Vec3> points;
  std::vector<std::uint32_t> ids;
  double next_lower_bound = 0;
};

class SliceSource {
 public:
  /// Runs the first pass and the sort. Throws core::InvalidInput for a bad slice size,
  /// core::InputError for an unreadable or empty file, core::OutputError when the temporary
  /// files cannot be written. `progress` hears "first pass" and "sort" (bytes).
  SliceSource(const SliceSourceOptions& o, const core::ProgressCallback& progress);
  /// The same source for `points`, the points of `o.input` already read in file order (an
  /// in-core run that decided to thin or denoise them): the file is not read again. Null: as above.
  SliceSource(const SliceSourceOptions& o, std::shared_ptr<const std::vector<core::Vec3>> points,
              const core::ProgressCallback& progress);
  ~SliceSource();
  SliceSource(const SliceSource&) = delete;
  SliceSource& operator=(const SliceSource&) = delete;

  /// Fills `out` with the next slice; false at the end of the file. Throws core::InputError for
  /// a file given a box that is not sorted along the axis.
  bool next(Slice& out);

  /// The points' bounding box, grown by denoise_radius(): a projection moves a point at most
  /// that far.
  const Box& bounds() const;
  /// Points in the file: counted by the first pass, or the header's count when a given box skipped
  /// it (0 for a headerless file then).
  std::uint64_t total_points() const;
  /// Points read so far, dropped ones included.
  std::uint64_t points_read() const;
  /// Points dropped by min_spacing so far.
  std::uint64_t points_dropped() const;
  /// With denoise_neighbours: the radius of the planes' neighbourhoods (0 without).
  double denoise_radius() const;
  /// The denoising planes' neighbours, given or decided (0: not denoised).
  int denoise_neighbours() const;
  /// The spacing points are thinned to (0: none dropped), given or decided.
  double min_spacing() const;
  /// With automatic_spacing: the decision and the estimate it rests on.
  const std::optional<AutomaticSpacing>& spacing_decision() const;
  /// 0 when the file was already sorted.
  std::uint64_t sorted_runs() const;
  double first_pass_seconds() const;
  double sort_seconds() const;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace convect::streaming
