// Format detection and the entry points of the point readers.
#include "convect/core/point_reader.hpp"

#include <algorithm>
#include <stdexcept>

#include "convect/core/error.hpp"
#include "io/file_names.hpp"
#include "io/ply_header.hpp"
#include "io/readers.hpp"
#include "io/text_scanner.hpp"

namespace convect::core {
namespace {

// The bytes looked at to recognise a file without a known extension.
constexpr std::size_t kSniffBytes = 64 << 10;

std::optional<PointFormat> format_from_extension(const std::string& path) {
  const std::string extension = io::lowercase_extension(path);
  if (extension == ".ply") return PointFormat::ply;
  if (extension == ".xyz" || extension == ".pts" || extension == ".txt") return PointFormat::xyz;
  if (extension == ".off") return PointFormat::off;
  if (extension == ".obj") return PointFormat::obj;
  return std::nullopt;
}

// Recognises "ply", an OFF keyword, an OBJ keyword or a number at the start of `head`.
std::optional<PointFormat> format_from_content(std::string_view head) {
  bool first_line = true;
  while (!head.empty()) {
    const auto end = std::min(head.find('\n'), head.size());
    std::string_view line = head.substr(0, end);
    head.remove_prefix(std::min(end + 1, head.size()));
    if (first_line && io::is_ply_magic(line)) return PointFormat::ply;
    first_line = false;
    line = line.substr(0, line.find('#'));
    std::string_view word;
    if (!io::Tokens(line).next(word)) continue;
    if (word.size() >= 3 && word.substr(word.size() - 3) == "OFF") return PointFormat::off;
    for (const char* keyword : {"v", "vn", "vt", "f", "o", "g", "s", "mtllib", "usemtl"})
      if (word == keyword) return PointFormat::obj;
    if (io::parse_double(word)) return PointFormat::xyz;
    return std::nullopt;
  }
  return std::nullopt;
}

}  // namespace

namespace io {

void start_batch(PointBatch& batch, std::size_t max_points) {
  if (max_points == 0) throw std::invalid_argument("PointReader::read: max_points must be > 0");
  batch.points.clear();
  batch.normals.clear();
}

}  // namespace io

PointFormat detect_point_format(const std::string& path) {
  if (const auto format = format_from_extension(path)) return *format;
  io::InputFile file(path);
  const std::size_t size = file.fill(kSniffBytes);
  if (const auto format = format_from_content(std::string_view(file.data(), size))) return *format;
  throw InputError(path, "", "unknown format (expected PLY, XYZ, OFF or OBJ)");
}

std::unique_ptr<PointReader> open_point_reader(const std::string& path, std::optional<PointFormat> format) {
  const PointFormat chosen = format ? *format : detect_point_format(path);
  io::InputFile file(path);
  switch (chosen) {
    case PointFormat::ply:
      return io::open_ply_points(std::move(file));
    case PointFormat::xyz:
      return io::open_xyz_points(std::move(file));
    case PointFormat::off:
      return io::open_off_points(std::move(file));
    case PointFormat::obj:
      return io::open_obj_points(std::move(file));
  }
  throw std::invalid_argument("open_point_reader: bad PointFormat");
}

PointBatch read_all_points(const std::string& path, std::optional<PointFormat> format) {
  constexpr std::size_t kBatch = 1 << 16;
  auto reader = open_point_reader(path, format);
  PointBatch all, batch;
  while (reader->read(batch, kBatch) > 0) {
    all.points.insert(all.points.end(), batch.points.begin(), batch.points.end());
    all.normals.insert(all.normals.end(), batch.normals.begin(), batch.normals.end());
  }
  if (all.points.empty()) throw InputError(path, "", "no points");
  return all;
}

}  // namespace convect::core
