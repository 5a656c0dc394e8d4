#include "convect/streaming/file_stream.hpp"

#include <chrono>
#include <future>
#include <limits>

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
  // The smoothing's samples go to the writer before the slice's patch.
  auto write = [&](Patch patch, std::vector<core::Vec3> samples, double bound) {
    if (writing.valid()) writing.get();  // rethrows the writer's error
    writing = std::async(std::launch::async, [&writer, smoothing, bound, p = std::move(patch),
                                               s = std::move(samples)]() mutable {
      if (smoothing) writer.take_samples(s, bound);
      writer.take(p);
      p = {};  // its memory goes now, not beside the engine's next eviction (StreamEngine::add_slice)
      s = {};
    });
    ++patches;
  };
  std::future<bool> reading = std::async(std::launch::async, [&] { return source.next(next); });
  while (reading.get()) {
    std::swap(slice, next);
    const std::uint64_t points_read = source.points_read();
    reading = std::async(std::launch::async, [&] { return source.next(next); });
    write(engine.add_slice(slice.points, slice.next_lower_bound, slice.ids.empty() ? nullptr : &slice.ids),
          smoothing ? slice.points : std::vector<core::Vec3>{}, slice.next_lower_bound);
    if (after_slice) after_slice({points_read, source.total_points(), patches, engine.stats()});
  }
  write(engine.finish(), {}, std::numeric_limits<double>::infinity());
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
