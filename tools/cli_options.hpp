#pragma once
// Command-line options of `convect`.
#include <optional>
#include <stdexcept>
#include <string>

#include "arguments.hpp"
#include "convect/core/mesh_io.hpp"
#include "convect/core/point_reader.hpp"
#include "convect/core/reconstruct.hpp"
#include "convect/streaming/stream_types.hpp"

namespace convect::tools {

struct CliOptions {
  std::string input;
  std::string output;
  std::optional<core::PointFormat> input_format;
  std::optional<core::MeshFormat> output_format;
  core::SurfaceMode mode = core::SurfaceMode::surface;
  double pocket_ratio = 0;
  int pocket_k = 4;
  std::string stats_path;
  bool stream = false;
  std::uint64_t slice_points = 50000;
  double slice_thickness = 0;
  streaming::Axis axis = streaming::Axis::z;
  std::optional<streaming::Box> bounds;
  std::string tmp_dir;
  std::uint64_t memory_limit_mb = 1024;
  bool quiet = false;
  bool help = false;
  bool version = false;
};

/// Parses argv. Throws UsageError.
CliOptions parse_cli(int argc, char** argv);

/// The text of `convect --help`.
std::string help_text();

}  // namespace convect::tools
