#pragma once
// Streaming point readers for PLY (ascii, binary little/big endian), XYZ, OFF and OBJ files.
// A reader hands points out in batches and never holds the whole file, so that files larger than
// memory can be streamed.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "convect/core/geometry_types.hpp"

namespace convect::core {

enum class PointFormat { ply, xyz, off, obj };

/// A batch of points; `normals` is empty or has one entry per point.
struct PointBatch {
  std::vector<Vec3> points;
  std::vector<Vec3> normals;
};

/// Reads points of one file in batches. Every coordinate handed out is finite: a NaN or infinite
/// coordinate, a non-numeric value, a truncated body or counts that do not match the header throw
/// InputError naming the file and the line or byte offset. Indices in messages ("vertex 4") count
/// from 0, lines and bytes as editors do (lines from 1, bytes from 0).
class PointReader {
 public:
  virtual ~PointReader() = default;
  PointReader(const PointReader&) = delete;
  PointReader& operator=(const PointReader&) = delete;

  /// Replaces the contents of `batch` with the next points of the file, at most `max_points`
  /// (> 0, else std::invalid_argument). Returns the number of points read; 0 means the end of the
  /// file was reached.
  virtual std::size_t read(PointBatch& batch, std::size_t max_points) = 0;

  /// The number of points the header declares (PLY, OFF), or nullopt for headerless formats.
  virtual std::optional<std::uint64_t> declared_count() const = 0;

  /// True when the file carries a normal per point (PLY nx/ny/nz, 6-column XYZ).
  virtual bool has_normals() const = 0;

  /// Bytes consumed so far and the file size, for progress reporting.
  virtual std::uint64_t bytes_read() const = 0;
  std::uint64_t file_size() const { return file_size_; }
  const std::string& path() const { return path_; }
  PointFormat format() const { return format_; }

 protected:
  PointReader(std::string path, PointFormat format, std::uint64_t file_size)
      : path_(std::move(path)), format_(format), file_size_(file_size) {}

 private:
  std::string path_;
  PointFormat format_;
  std::uint64_t file_size_;
};

/// The format of `path` from its extension (.ply .xyz .pts .txt .off .obj, case-insensitive),
/// else from its first bytes ("ply", "OFF", numeric text). Throws InputError("unknown format").
PointFormat detect_point_format(const std::string& path);

/// Opens `path` for reading points; `format` overrides detection. Throws InputError when the file
/// cannot be opened, is empty, or has a malformed header.
std::unique_ptr<PointReader> open_point_reader(const std::string& path,
                                               std::optional<PointFormat> format = std::nullopt);

/// Reads the whole file (convenience for in-core use and tests). Throws InputError on a file with
/// no points.
PointBatch read_all_points(const std::string& path, std::optional<PointFormat> format = std::nullopt);

}  // namespace convect::core
