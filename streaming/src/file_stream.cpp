#include "convect/streaming/file_stream.hpp"

#include <chrono>

#include "convect/streaming/patch_writer.hpp"
#include "convect/streaming/stream_engine.hpp"
#include "convect/core/stopwatch.hpp"

namespace convect::streaming {
namespace {

using core::Clock;
using core::seconds_since;

}  // namespace

FileStreamStats stream_file(const FileStreamOptions& o, const core::ProgressCallback& progress,
                            const SliceProgressCallback& after_slice) {
  FileStreamStats stats;
  SliceSource source(o.source, progress);
  stats.first_pass_seconds = source.first_pass_seconds();
  stats.sort_seconds = source.sort_seconds();
  stats.sorted_runs = source.sorted_runs();

  auto t0 = Clock::now();
  StreamOptions so = o.stream;
  so.bounds = source.bounds();
  so.axis = o.source.axis;
  StreamEngine engine(so);
  PatchWriter writer(o.output, o.output_format, so.mode == core::SurfaceMode::surface);
  Slice slice;
  while (source.next(slice)) {
    writer.take(engine.add_slice(slice.points, slice.next_lower_bound, slice.ids.empty() ? nullptr : &slice.ids));
    if (after_slice) after_slice({source.points_read(), source.total_points(), writer.patches(), engine.stats()});
  }
  writer.take(engine.finish());
  stats.points_dropped = source.points_dropped();
  stats.stream_seconds = seconds_since(t0);
  stats.engine = engine.stats();
  stats.patches = writer.patches();
  stats.max_open_vertices = writer.max_open_vertices();
  stats.split_vertices = writer.added_vertices();
  t0 = Clock::now();
  writer.finish();
  stats.write_seconds = seconds_since(t0);
  return stats;
}

}  // namespace convect::streaming
