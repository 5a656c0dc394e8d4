#pragma once
// Streaming a point file through the engine into a mesh file, holding neither whole (paper 001
// section 3.2): the file is read in batches cut into slices along the sweep axis, and patches go
// to a MeshStreamWriter as they arrive.
#include <cstdint>
#include <optional>
#include <string>

#include "convect/core/mesh_io.hpp"
#include "convect/core/point_reader.hpp"
#include "convect/core/progress.hpp"
#include "convect/streaming/stream_types.hpp"

namespace convect::streaming {

struct FileStreamOptions {
  std::string input;
  std::optional<core::PointFormat> input_format;
  std::string output;
  core::MeshFormat output_format = core::MeshFormat::ply_binary;
  Axis axis = Axis::z;
  /// Points per slice (used when slice_thickness is 0).
  std::uint64_t slice_points = 50000;
  /// When > 0, slices are bands of this thickness along the axis instead.
  double slice_thickness = 0;
  /// The bounding box; when absent, a first pass over the file computes it and checks whether
  /// the file is sorted along the axis. A given box means the file is taken as sorted.
  std::optional<Box> bounds;
  /// Where an unsorted file is sorted out of core, and how much memory a sorted run may take.
  std::string tmp_dir;
  std::uint64_t memory_limit_bytes = std::uint64_t{1} << 30;
  core::SurfaceMode mode = core::SurfaceMode::surface;
  double pocket_ratio = 0;
  int pocket_k = 4;
};

struct FileStreamStats {
  StreamStats engine;
  std::uint64_t patches = 0;
  std::uint64_t max_open_vertices = 0;  // announced, not yet retired: the writer's map
  std::uint64_t sorted_runs = 0;  // 0: the file was already sorted
  double first_pass_seconds = 0;
  double sort_seconds = 0;
  double stream_seconds = 0;
  double write_seconds = 0;
};

/// Streams `o.input` into `o.output`, sorting it out of core first when it is not sorted along
/// the axis. Throws core::InputError for an unreadable file, SliceError for a point outside a
/// given box or out of order in a file given a box, core::OutputError when the output or the
/// temporary files cannot be written; nothing is left under `o.output`, and no temporary file,
/// on failure. `progress` hears "first pass" and "sort" (bytes) and "stream" (points).
FileStreamStats stream_file(const FileStreamOptions& o, const core::ProgressCallback& progress);

}  // namespace convect::streaming
