#include "convect/streaming/file_stream.hpp"

#include <chrono>
#include <future>
#include <limits>
#include <optional>

#include "convect/streaming/automatic_spacing.hpp"
#include "convect/streaming/patch_writer.hpp"
#include "convect/streaming/stream_engine.hpp"
#include "convect/core/stopwatch.hpp"
#include "convect/core/surface_smoothing.hpp"

namespace convect::streaming {
namespace {

using core::Clock;
using core::seconds_since;

}  // namespace

FileStreamStats stream_file(const FileStreamOptions& o, const core::ProgressCallback& progress,
                            const SliceProgressCallback& after_slice) {
  FileStreamStats stats;
  SliceSourceOptions source_options = o.source;
  source_options.denoise_threads = 1;  // its thread runs beside the engine's (below)
  SliceSource source(source_options, progress);
  stats.first_pass_seconds = source.first_pass_seconds();
  stats.sort_seconds = source.sort_seconds();
  stats.sorted_runs = source.sorted_runs();
  stats.min_spacing = source.min_spacing();
  stats.spacing_decision = source.spacing_decision();
  stats.denoise = source.denoise_neighbours();
  stats.denoise_radius = source.denoise_radius();

  auto t0 = Clock::now();
  StreamOptions so = o.stream;
  so.bounds = source.bounds();
  so.axis = o.source.axis;
  stats.smoothing_neighbours = smoothing_neighbours(so.mode, o.smooth, source.spacing_decision());
  const bool smoothing = stats.smoothing_neighbours > 0;
  so.announce_floor = smoothing;
  const double radius = smoothing ? core::smoothing_radius(source.min_spacing()) : 0;
  StreamEngine engine(so);
  PatchWriter writer(o.output, o.output_format, so.mode == core::SurfaceMode::surface);
  if (smoothing) writer.smooth(so.axis, stats.smoothing_neighbours, radius);
  // Three stages on two cores: while the engine takes a slice, the next one is read and the
  // previous patch written, one of each at a time (memory: one slice and one patch more). The
  // futures wait for their work when destroyed, before what it uses goes (an error midway).
  Slice slice, next;
  std::uint64_t patches = 0;
  std::future<void> writing;
  // A slice's patch with the smoothing's samples, which go to the writer first.
  struct Written {
    Patch patch;
    std::vector<core::Vec3> samples;
    double bound;
  };
  auto write = [&](Written w) {
    if (writing.valid()) writing.get();  // rethrows the writer's error
    writing = std::async(std::launch::async, [&writer, smoothing, w = std::move(w)]() mutable {
      if (smoothing) writer.take_samples(w.samples, w.bound);
      writer.take(w.patch);
      w = {};  // its memory goes now, not beside the engine's next eviction
    });
  };
  // The latest slice's patch is written once another slice comes (as the engine takes it, after
  // its eviction: StreamEngine::add_slice), or after the end's steps: the writer's tables grow
  // with the last, large patch, and would add to the end's peak (the 1M triceratops scan in 50k
  // slices: 205 MB against 193 MB).
  std::optional<Written> latest;
  std::future<bool> reading = std::async(std::launch::async, [&] { return source.next(next); });
  while (reading.get()) {
    if (latest) write(std::move(*latest));
    std::swap(slice, next);
    const std::uint64_t points_read = source.points_read();
    reading = std::async(std::launch::async, [&] { return source.next(next); });
    latest = Written{engine.add_slice(slice.points, slice.next_lower_bound, slice.ids.empty() ? nullptr : &slice.ids),
                     smoothing ? slice.points : std::vector<core::Vec3>{}, slice.next_lower_bound};
    ++patches;
    if (after_slice) after_slice({points_read, source.total_points(), patches, engine.stats()});
  }
  Patch end = engine.finish();
  ++patches;
  if (latest) write(std::move(*latest));
  write({std::move(end), {}, std::numeric_limits<double>::infinity()});
  writing.get();
  stats.points_dropped = source.points_dropped();
  stats.stream_seconds = seconds_since(t0);
  stats.engine = engine.stats();
  stats.patches = patches;
  stats.max_open_vertices = writer.max_open_vertices();
  stats.split_vertices = writer.added_vertices();
  stats.untangled_edges = writer.untangled_edges();
  stats.smoothed_vertices = writer.smoothed_vertices();
  stats.smoothing_held = writer.smoothing_held();
  stats.max_samples = writer.max_samples();
  t0 = Clock::now();
  writer.finish();
  stats.turned_sheets = writer.turned_sheets();
  stats.write_seconds = seconds_since(t0);
  return stats;
}

}  // namespace convect::streaming
