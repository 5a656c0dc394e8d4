#pragma once
// The flags `convect` and `convect-replay` share: reconstruction parameters, file formats and
// the slicing of a file into a stream, parsed and documented once.
#include <cstdint>
#include <optional>
#include <string>

#include "arguments.hpp"
#include "convect/core/mesh_io.hpp"
#include "convect/core/point_reader.hpp"
#include "convect/core/reconstruct.hpp"
#include "convect/streaming/slice_source.hpp"

namespace convect::tools {

struct SharedFlags {
  std::optional<core::PointFormat> input_format;
  std::optional<core::MeshFormat> output_format;
  core::SurfaceMode mode = core::SurfaceMode::surface;
  double pocket_ratio = core::kDefaultPocketRatio;
  int pocket_k = 4;
  std::size_t bubble_cells = core::kDefaultBubbleCells;
  std::size_t fill_holes = core::kDefaultFilledHoleEdges;
  /// `--open`: keep every thin sheet the convection on thin parts leaves; `--closed`: keep none;
  /// neither: keep the large ones (core::ThinParts::automatic).
  bool open = false;
  bool closed = false;
  /// `--nested`: SHRINK again on the points each pass leaves unreached (surfaces nested inside).
  bool nested = false;
  std::uint64_t slice_points = 50000;
  double slice_thickness = 0;
  streaming::Axis axis = streaming::Axis::z;
  std::optional<streaming::Box> bounds;
  std::string tmp_dir;
  std::uint64_t memory_limit_mb = 1024;
  /// `--min-spacing S`: thin the points to S (0: keep every point). Without it the default
  /// surface thins them as streaming/automatic_spacing.hpp decides, `--raw` keeps every point.
  std::optional<double> min_spacing;
  /// `--min-spacing auto`, given.
  bool min_spacing_auto = false;
  /// `--denoise K`: the planes' neighbours (0: no denoising); absent or `auto`: as the noise
  /// decides (streaming/automatic_spacing.hpp).
  std::optional<int> denoise;
  /// `--smooth K` (0: none); without it the default surface smooths where the automatic
  /// thinning thinned (streaming::smoothing_neighbours).
  std::optional<int> smooth;
  /// The streaming regime: N > 0 bounded with a horizon of N slices (the default), 0 exact.
  unsigned max_lag = streaming::kDefaultMaxLag;
  /// `--horizon-depth F`: the bounded regime's least horizon depth (fraction of the diagonal).
  std::optional<double> horizon_depth;
};

/// When args.current() is a shared flag, consumes it (and its value) into `f` and returns true.
/// Throws UsageError for a bad value.
bool parse_shared_flag(Arguments& args, SharedFlags& f);

/// Throws UsageError for shared flags that exclude each other (the default surface's flags with
/// --raw), once all are parsed, and for a --tmp-dir that is no directory.
void check_shared_flags(const SharedFlags& f);

/// Throws core::OutputError when the folder OUTPUT would be written in does not exist.
void check_output_folder(const std::string& output);

/// Throws UsageError when writing OUTPUT or a second file (`side`, empty for none, given by the
/// flag `side_flag`: the statistics file by default) would destroy something: either names the
/// input or the other, or an existing file that is not a regular one (a device, a directory),
/// which the finished file would replace; or when the second file's folder does not exist or
/// cannot be written (for --stats found only at the end, after the mesh was written).
void check_paths(const std::string& input, const std::string& output, const std::string& side,
                 const std::string& side_flag = "--stats");

/// Help lines for the reconstruction and format flags.
std::string reconstruction_flags_help();
/// Help lines for the slicing flags.
std::string slicing_flags_help();

/// Help lines for the streaming regime flags.
std::string regime_flags_help();

/// The in-core reconstruction's options under these flags (progress left to the caller).
core::ReconstructionOptions reconstruction_options(const SharedFlags& f);

/// The engine's options under these flags (the bounds are left to the caller).
streaming::StreamOptions stream_options(const SharedFlags& f);

/// Whether the spacing is decided from the noise (`--min-spacing auto`, the default surface's
/// default).
bool automatic_spacing(const SharedFlags& f);

/// How `input` is cut into slices under these flags.
streaming::SliceSourceOptions slice_source_options(const SharedFlags& f, const std::string& input);

}  // namespace convect::tools
