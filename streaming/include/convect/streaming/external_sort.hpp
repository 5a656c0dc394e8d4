#pragma once
// Out-of-core sorting of a point file along the sweep axis, so that files of any size can be
// streamed: sorted runs that fit the memory limit are written zstd-compressed to temporary files
// (core/scratch_file.hpp: nameless once open, so no run outlives the process, however it ends),
// merged a few dozen at a time as they come (so that merging stays within the memory limit and
// the open files few, however many runs), and the last few merged on the fly. Ties keep file
// order: the result is the file's stable sort.
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "convect/core/point_reader.hpp"
#include "convect/core/progress.hpp"
#include "convect/streaming/stream_types.hpp"

namespace convect::streaming {

/// Points in input order: replaces `out` with the next ones, at most `max`, and returns how many
/// (0 at the end).
using PointSource = std::function<std::size_t(std::vector<core::Vec3>& out, std::size_t max)>;

/// The points of `reader`'s file in file order, reporting its bytes to `progress` (when set) as
/// `stage`.
PointSource file_points(std::unique_ptr<core::PointReader> reader, const char* stage, core::ProgressCallback progress);
/// `points` in their order.
PointSource memory_points(std::shared_ptr<const std::vector<core::Vec3>> points);

/// Where to sort without a folder given: the system's temporary folder (TMPDIR, else /tmp).
/// Throws core::OutputError naming it when it is not a folder.
std::string default_sort_folder();

class ExternalSort {
 public:
  /// Sorts the points `source` hands out (position = their rank in it), as the constructor below
  /// sorts a file's; no points is no error (read() then ends at once).
  ExternalSort(const PointSource& source, Axis axis, const std::string& tmp_dir, std::uint64_t memory_limit_bytes);
  /// Reads `input` once into sorted runs of half `memory_limit_bytes` each (written as temporary
  /// files in `tmp_dir` when more than one is needed; the other half is for merging them).
  /// Throws core::InputError for the input, core::OutputError when the temporary files cannot be
  /// written.
  ExternalSort(const std::string& input, std::optional<core::PointFormat> format, Axis axis,
               const std::string& tmp_dir, std::uint64_t memory_limit_bytes, const core::ProgressCallback& progress);
  /// Closes (so frees) the temporary files.
  ~ExternalSort();
  ExternalSort(const ExternalSort&) = delete;
  ExternalSort& operator=(const ExternalSort&) = delete;

  /// Replaces `out` with the next points in sorted order, at most `max`, and `positions` with
  /// their indices in the file; returns how many (0 at the end).
  std::size_t read(std::vector<core::Vec3>& out, std::vector<std::uint32_t>& positions, std::size_t max);

  /// The sorted runs the input made (1 when it fit in memory).
  std::size_t runs() const;
  std::uint64_t points() const;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace convect::streaming
