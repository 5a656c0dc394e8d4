#pragma once
// Streaming a point file through the engine into a mesh file, holding neither whole (paper 001
// section 3.2): a SliceSource cuts the file into slices, and patches go to a PatchWriter as they
// arrive.
#include <cstdint>
#include <functional>
#include <optional>
#include <string>

#include "convect/core/mesh_io.hpp"
#include "convect/core/progress.hpp"
#include "convect/streaming/slice_source.hpp"
#include "convect/streaming/stream_types.hpp"

namespace convect::streaming {

struct FileStreamOptions {
  SliceSourceOptions source;
  std::string output;
  core::MeshFormat output_format = core::MeshFormat::ply_binary;
  /// The engine's options; the bounds and the axis come from `source`.
  StreamOptions stream;
  /// Default surface: `--smooth K` (0: none), or the automatic choice when not given
  /// (smoothing_neighbours in automatic_spacing.hpp); the radius comes from the points' thinning
  /// (core::smoothing_radius).
  std::optional<int> smooth;
};

/// Where a stream stands after a slice, for progress reports.
struct SliceProgress {
  std::uint64_t points_read = 0;
  std::uint64_t total_points = 0;  // 0 when not known (a file read in one pass)
  std::uint64_t patches = 0;
  const StreamStats& engine;       // vertices held now: the active band
};
using SliceProgressCallback = std::function<void(const SliceProgress&)>;

struct FileStreamStats {
  StreamStats engine;
  std::uint64_t patches = 0;
  std::uint64_t max_open_vertices = 0;  // announced, not yet retired: the writer's map
  int smoothing_neighbours = 0;         // the smoothing's k (0: none)
  std::uint64_t smoothed_vertices = 0;  // the smoothing's (core::SmoothingCounts)
  std::uint64_t smoothing_held = 0;
  std::uint64_t max_samples = 0;        // the most samples the smoothing held at once
  std::uint64_t split_vertices = 0;     // copies made by the manifold split (default mode)
  std::uint64_t untangled_edges = 0;    // edges the split paired another way (core::split_non_manifold)
  std::uint64_t turned_sheets = 0;      // sheets written in parts, turned once complete (PatchWriter)
  std::uint64_t sorted_runs = 0;  // 0: the file was already sorted
  std::uint64_t points_dropped = 0;  // by --min-spacing
  double min_spacing = 0;            // given or decided (SliceSource::min_spacing)
  std::optional<AutomaticSpacing> spacing_decision;
  int denoise = 0;                   // the denoising planes' neighbours (SliceSource::denoise_neighbours)
  double denoise_radius = 0;
  double first_pass_seconds = 0;
  double sort_seconds = 0;
  double stream_seconds = 0;
  double write_seconds = 0;
};

/// Streams `o.source.input` into `o.output`, sorting it out of core first when it is not sorted
/// along the axis. Throws core::InputError for an unreadable file, SliceError for a point
/// outside a given box, core::OutputError when the output or the temporary files cannot be
/// written; nothing is left under `o.output`, and no temporary file, on failure. `progress`
/// hears "first pass" and "sort" (bytes); `after_slice`, when set, hears every slice.
FileStreamStats stream_file(const FileStreamOptions& o, const core::ProgressCallback& progress,
                            const SliceProgressCallback& after_slice = {});

}  // namespace convect::streaming
