#include "convect/streaming/file_stream.hpp"

#include <chrono>
#include <cmath>
#include <filesystem>
#include <limits>
#include <sstream>
#include <unordered_map>

#include "convect/core/error.hpp"
#include "convect/core/mesh_stream_writer.hpp"
#include "convect/streaming/external_sort.hpp"
#include "convect/streaming/stream_engine.hpp"

namespace convect::streaming {
namespace {

using Clock = std::chrono::steady_clock;
constexpr std::size_t kBatch = 1u << 16;

std::string format(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }
double coord(const core::Vec3& p, Axis a) { return a == Axis::x ? p.x : a == Axis::y ? p.y : p.z; }

/// First pass: the bounding box, the point count, and whether the file is sorted.
Box scan(const FileStreamOptions& o, std::uint64_t& count, bool& sorted, const core::ProgressCallback& progress) {
  auto reader = core::open_point_reader(o.input, o.input_format);
  core::PointBatch batch;
  Box b{{INFINITY, INFINITY, INFINITY}, {-INFINITY, -INFINITY, -INFINITY}};
  double last = -INFINITY;
  count = 0;
  sorted = true;
  while (reader->read(batch, kBatch) > 0) {
    for (const core::Vec3& p : batch.points) {
      const double c = coord(p, o.axis);
      sorted = sorted && c >= last;
      last = c;
      b.min = {std::min(b.min.x, p.x), std::min(b.min.y, p.y), std::min(b.min.z, p.z)};
      b.max = {std::max(b.max.x, p.x), std::max(b.max.y, p.y), std::max(b.max.z, p.z)};
      ++count;
    }
    if (progress) progress({"first pass", reader->bytes_read(), reader->file_size()});
  }
  if (count == 0) throw core::InputError(o.input, "", "no points");
  return b;
}

/// Hands patches to the mesh writer, numbering vertices in announcement order and forgetting
/// them when retired.
class PatchSink {
 public:
  explicit PatchSink(core::MeshStreamWriter& writer) : writer_(writer) {}
  void take(const Patch& p, FileStreamStats& stats) {
    ++stats.patches;
    for (const PatchVertex& v : p.new_vertices) index_[v.id] = writer_.add_vertex(v.position);
    for (const auto& t : p.triangles) writer_.add_triangle({index_.at(t[0]), index_.at(t[1]), index_.at(t[2])});
    stats.max_open_vertices = std::max<std::uint64_t>(stats.max_open_vertices, index_.size());
    for (std::uint64_t id : p.retired) index_.erase(id);
  }

 private:
  core::MeshStreamWriter& writer_;
  std::unordered_map<std::uint64_t, std::uint32_t> index_;
};

}  // namespace

FileStreamStats stream_file(const FileStreamOptions& o, const core::ProgressCallback& progress) {
  if (o.slice_thickness == 0 && o.slice_points == 0) throw core::InvalidInput("slice size must be positive");
  if (!(o.slice_thickness >= 0) || !std::isfinite(o.slice_thickness))
    throw core::InvalidInput("slice thickness must be a finite number >= 0");
  FileStreamStats stats;
  auto t0 = Clock::now();
  std::uint64_t total = 0;
  bool sorted = true;
  StreamOptions so;
  so.bounds = o.bounds ? *o.bounds : scan(o, total, sorted, progress);
  stats.first_pass_seconds = seconds_since(t0);

  // The points in sweep order: the file itself, or its out-of-core sort.
  t0 = Clock::now();
  std::unique_ptr<ExternalSort> sorter;
  std::unique_ptr<core::PointReader> reader;
  if (sorted) {
    reader = core::open_point_reader(o.input, o.input_format);
  } else {
    sorter = std::make_unique<ExternalSort>(o.input, o.input_format, o.axis,
                                            o.tmp_dir.empty() ? std::filesystem::temp_directory_path().string() : o.tmp_dir,
                                            o.memory_limit_bytes, progress);
    stats.sorted_runs = sorter->runs();
  }
  stats.sort_seconds = seconds_since(t0);
  core::PointBatch batch;
  std::vector<std::uint32_t> positions;  // file positions of a sorted batch, used as ids
  auto next_batch = [&]() -> std::size_t {
    return sorter ? sorter->read(batch.points, positions, kBatch) : reader->read(batch, kBatch);
  };
  so.axis = o.axis;
  so.mode = o.mode;
  so.pocket_ratio = o.pocket_ratio;
  so.pocket_k = o.pocket_k;

  t0 = Clock::now();
  StreamEngine engine(so);
  core::MeshStreamWriter writer(o.output, o.output_format);
  PatchSink sink(writer);
  std::vector<core::Vec3> slice;
  std::vector<std::uint32_t> slice_ids;
  double band_top = -INFINITY;  // slice_thickness: the current slice holds points below it
  double last = -INFINITY;      // the previous point's coordinate, to catch an unsorted file
  std::uint64_t read = 0;
  auto send = [&](double bound) {
    sink.take(engine.add_slice(slice, bound, sorter ? &slice_ids : nullptr), stats);
    slice.clear();
    slice_ids.clear();
  };
  while (next_batch() > 0) {
    for (std::size_t i = 0; i < batch.points.size(); ++i) {
      const core::Vec3& p = batch.points[i];
      const double c = coord(p, o.axis);
      if (c < last)
        throw core::InputError(o.input, "point " + std::to_string(read + i),
                               std::string("not sorted along ") + (o.axis == Axis::x ? "x" : o.axis == Axis::y ? "y" : "z") +
                                   ": " + format(c) + " follows " + format(last) +
                                   " (a file streamed with a given bounding box must be sorted; without one it is sorted out of core)");
      last = c;
      if (o.slice_thickness > 0) {
        if (band_top == -INFINITY) band_top = c + o.slice_thickness;
        if (c >= band_top) {
          send(band_top);
          band_top = band_top + o.slice_thickness * std::floor((c - band_top) / o.slice_thickness + 1);
        }
      }
      slice.push_back(p);
      if (sorter) slice_ids.push_back(positions[i]);
      if (o.slice_thickness == 0 && slice.size() == o.slice_points) send(c);  // no later point lies below c
    }
    read += batch.points.size();
    if (progress) progress({"stream", read, total ? total : read});
  }
  if (read == 0) throw core::InputError(o.input, "", "no points");
  if (!slice.empty()) send(coord(slice.back(), o.axis));
  sink.take(engine.finish(), stats);
  stats.stream_seconds = seconds_since(t0);
  stats.engine = engine.stats();
  t0 = Clock::now();
  writer.finish();
  stats.write_seconds = seconds_since(t0);
  return stats;
}

}  // namespace convect::streaming
