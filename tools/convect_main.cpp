// `convect`: reconstructs a triangle mesh from a point file (see --help).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <numeric>
#include <sstream>

#ifdef __GLIBC__
#include <malloc.h>
#endif

#include "cli_options.hpp"
#include "convect/core/error.hpp"
#include "convect/core/mesh_io.hpp"
#include "convect/core/mesh_topology.hpp"
#include "convect/core/point_reader.hpp"
#include "convect/core/reconstruct.hpp"
#include "convect/core/surface_smoothing.hpp"
#include "convect/streaming/file_stream.hpp"
#include "convect/streaming/slice_source.hpp"
#include "process_memory.hpp"
#include "progress_printer.hpp"
#include "convect/core/stopwatch.hpp"

namespace {

using namespace convect;
using core::Clock;
using core::seconds_since;


/// The points thinning dropped, and the spacing it took (0: none), decided from the noise or given.
struct Thinning {
  double spacing = 0;
  std::optional<streaming::AutomaticSpacing> decision;
  std::uint64_t dropped = 0;
  int denoise = 0;  // the denoising planes' neighbours (0: not denoised)
  double denoise_radius = 0;
};

/// The thinned or denoised points of the slice source, for reconstruct(feed): they are read,
/// thinned and projected on the feed's thread while the triangulation takes those already made
/// (a 1M scan's denoising took 2.3 s before its 5.3 s triangulation could start).
class SourceFeed : public core::PointFeed {
 public:
  /// `read`: the input's points when already read, else null (the source reads the file).
  SourceFeed(const streaming::SliceSourceOptions& so, std::shared_ptr<const std::vector<core::Vec3>> read,
             const core::ProgressCallback& bytes)
      : source_(so, std::move(read), bytes) {}
  bool next(std::vector<core::Vec3>& points, std::vector<std::uint32_t>& positions) override {
    if (!source_.next(slice_)) return false;
    points = std::move(slice_.points);
    if (slice_.ids.empty()) {
      positions.resize(points.size());
      std::iota(positions.begin(), positions.end(), given_);
    } else {
      positions = std::move(slice_.ids);
    }
    given_ += static_cast<std::uint32_t>(points.size());
    return true;
  }
  std::uint64_t expected_points() const override { return source_.total_points(); }
  const streaming::SliceSource& source() const { return source_; }

 private:
  streaming::SliceSource source_;
  streaming::Slice slice_;
  std::uint32_t given_ = 0;
};

/// The input's points, or (thinned or denoised) a feed of them.
struct Input {
  core::PointBatch batch;
  std::unique_ptr<SourceFeed> feed;
};

/// What the slice source decided about the noise, as `thinning` tells it.
void take_decision(const streaming::SliceSource& source, Thinning& thinning) {
  thinning.spacing = source.min_spacing();
  thinning.dropped = source.points_dropped();
  thinning.denoise = source.denoise_neighbours();
  thinning.denoise_radius = source.denoise_radius();
  if (source.spacing_decision()) thinning.decision = source.spacing_decision();
}

/// Reads every point of the input in batches, reporting progress by bytes. Thinned (--min-spacing,
/// or as the noise decides) or denoised, a feed of the points the slice source keeps, taken in the
/// order --stream takes them (sorted along --axis) so that in-core and streamed runs take the same
/// points.
Input read_points(const tools::CliOptions& o, tools::ProgressPrinter& progress, Thinning& thinning) {
  auto bytes = [&](const core::Progress& p) { progress.report(p, "bytes"); };
  // Thinned or denoised: the points the stream's slice source sends, as a feed numbered by input
  // position, as the stream's ids are (the sheet steps' orders follow the ids).
  auto read_through_source = [&](streaming::SliceSourceOptions so,
                                 std::shared_ptr<const std::vector<core::Vec3>> read = nullptr) {
    so.denoise_threads = 1;  // beside the triangulation
    Input in;
    in.feed = std::make_unique<SourceFeed>(so, std::move(read), bytes);
    take_decision(in.feed->source(), thinning);
    return in;
  };
  auto read_thinned = [&](double spacing, std::shared_ptr<const std::vector<core::Vec3>> read = nullptr) {
    streaming::SliceSourceOptions so = tools::slice_source_options(o, o.input);
    so.automatic_spacing = false;
    so.min_spacing = spacing;
    return read_through_source(so, std::move(read));
  };
  if (o.denoise.value_or(0) > 0) return read_through_source(tools::slice_source_options(o, o.input));
  if (!tools::automatic_spacing(o) && o.min_spacing.value_or(0) > 0) return read_thinned(*o.min_spacing);
  Input in;
  core::PointBatch& all = in.batch;
  core::PointBatch batch;
  auto reader = core::open_point_reader(o.input, o.input_format);
  while (reader->read(batch, 1u << 16) > 0) {
    all.points.insert(all.points.end(), batch.points.begin(), batch.points.end());
    progress.report({"read", reader->bytes_read(), reader->file_size()}, "bytes");
  }
  progress.report({"read", reader->file_size(), reader->file_size()}, "bytes");
  if (all.points.empty()) throw core::InputError(o.input, "", "no points");
  if (!tools::automatic_spacing(o)) return in;
  // The stream decides on its first points along the axis (SliceSource): the same ones here.
  thinning.decision =
      streaming::automatic_spacing(streaming::noise_of_first(streaming::first_along(all.points, o.axis)), !o.denoise);
  if (thinning.decision->denoise == 0 && thinning.decision->spacing == 0) return in;
  // The slice source takes the points read: it decides the same, and denoises or thins them.
  auto read = std::make_shared<const std::vector<core::Vec3>>(std::move(all.points));
  all = {};
  if (thinning.decision->denoise > 0) return read_through_source(tools::slice_source_options(o, o.input), read);
  return read_thinned(thinning.decision->spacing, read);
}

/// Says so when the points were thinned or denoised because of the noise (streaming/automatic_spacing.hpp).
void report_thinning(const tools::CliOptions& o, const Thinning& t) {
  if (o.quiet || !t.decision) return;
  const core::NoiseEstimate& e = t.decision->estimate;
  if (t.decision->denoise > 0) {
    std::fprintf(stderr,
                 "points denoised onto the planes of their %d nearest (noise deviation about %.3g, sample spacing about "
                 "%.3g; --denoise 0 leaves them)\n",
                 t.decision->denoise, e.deviation, e.spacing);
    return;
  }
  if (t.spacing == 0) return;
  std::fprintf(stderr,
               "the noise looks thicker than half the sample spacing (deviation about %.3g, spacing about %.3g): "
               "points thinned to --min-spacing %.4g, %llu dropped (--min-spacing 0 keeps every point)\n",
               e.deviation, e.spacing, t.spacing, static_cast<unsigned long long>(t.dropped));
}

void save_text(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::trunc);
  out << text;
  out.close();
  if (!out) throw core::OutputError(path, "cannot write the statistics file");
}

/// The statistics' line for a noise estimate.
std::string noise_json(const char* name, const core::NoiseEstimate& e) {
  std::ostringstream j;
  j << "  \"" << name << "\": {\"deviation\": " << e.deviation << ", \"spacing\": " << e.spacing << ", \"samples\": " << e.samples
    << "},\n";
  return j.str();
}

/// The opening of a statistics file: what ran on what.
void start_stats(std::ostringstream& j, const tools::CliOptions& o, const Thinning& thinning, int smooth) {
  j.precision(6);
  j << "{\n"
    << "  \"input\": \"" << o.input << "\",\n"
    << "  \"output\": \"" << o.output << "\",\n"
    << "  \"mode\": \"" << (o.mode == core::SurfaceMode::raw ? "raw" : "surface") << "\",\n"
    << "  \"pocket_ratio\": " << o.pocket_ratio << ",\n"
    << "  \"pocket_k\": " << o.pocket_k << ",\n"
    << "  \"bubble_cells\": " << o.bubble_cells << ",\n"
    << "  \"fill_holes\": " << o.fill_holes << ",\n"
    << "  \"min_spacing\": " << thinning.spacing << ",\n"
    << "  \"min_spacing_auto\": " << (thinning.decision ? "true" : "false") << ",\n"
    << "  \"denoise\": " << thinning.denoise << ",\n"
    << "  \"denoise_radius\": " << thinning.denoise_radius << ",\n"
    << "  \"smooth\": " << smooth << ",\n";
  if (thinning.decision) j << noise_json("spacing_decision_noise", thinning.decision->estimate);
}

void write_stats(const tools::CliOptions& o, const core::Reconstruction& r, const Thinning& thinning, double read_s,
                 double write_s, double total_s) {
  const core::ReconstructionStats& s = r.stats;
  const core::Mesh& mesh = r.mesh;
  const core::EdgeCounts edges = core::count_edges(mesh);
  std::ostringstream j;
  start_stats(j, o, thinning, r.smoothing_neighbours);
  j << "  \"points_read\": " << s.input_points + thinning.dropped << ",\n"
    << "  \"points_dropped\": " << thinning.dropped << ",\n"
    << "  \"duplicates_merged\": " << s.duplicates_merged << ",\n"
    << "  \"vertices\": " << s.vertices << ",\n"
    << "  \"cells\": " << s.finite_cells << ",\n"
    << "  \"swept_cells\": " << s.swept_cells << ",\n"
    << "  \"collapses\": " << s.collapses << ",\n"
    << "  \"triangles\": " << s.triangles << ",\n"
    << "  \"thin_facets\": " << s.thin_facets << ",\n"
    << "  \"bubble_triangles\": " << s.bubble_triangles << ",\n"
    << "  \"bubble_sides\": " << s.bubble_sides << ",\n"
    << "  \"sheet_fins\": " << s.sheet_fins << ",\n"
    << "  \"rim_samples\": " << s.rim_samples << ",\n"
    << "  \"hole_fillers\": " << s.hole_fillers << ",\n"
    << "  \"nested_passes\": " << s.nested_passes << ",\n"
    << "  \"tunnel_plugs\": " << s.tunnel_plugs << ",\n"
    << "  \"smoothed_vertices\": " << s.smoothed_vertices << ",\n"
    << "  \"smoothing_held\": " << s.smoothing_held << ",\n"
    << "  \"thin_kept\": " << s.thin_kept << ",\n"
    << "  \"split_vertices\": " << s.split_vertices << ",\n"
    << "  \"paired_edges\": " << s.paired_edges << ",\n"
    << "  \"untangled_edges\": " << s.untangled_edges << ",\n"
    << noise_json("noise", s.noise)
    << "  \"components\": " << core::count_components(mesh) << ",\n"
    << "  \"boundary_edges\": " << edges.boundary << ",\n"
    << "  \"non_manifold_edges\": " << edges.non_manifold << ",\n"
    << "  \"seconds\": {\"read\": " << read_s << ", \"delaunay\": " << s.delaunay_seconds
    << ", \"convection\": " << s.convection_seconds << ", \"extraction\": " << s.extraction_seconds
    << ", \"write\": " << write_s << ", \"total\": " << total_s << "},\n"
    << "  \"peak_rss_bytes\": " << tools::peak_rss_bytes() << "\n"
    << "}\n";
  save_text(o.stats_path, j.str());
}

/// The thinning a stream took.
Thinning thinning_of(const streaming::FileStreamStats& s) {
  return {s.min_spacing, s.spacing_decision, s.points_dropped, s.denoise, s.denoise_radius};
}

void write_stream_stats(const tools::CliOptions& o, const streaming::FileStreamStats& s, double total_s) {
  std::ostringstream j;
  const streaming::StreamStats::RebuildHeap& heap = s.engine.largest_rebuild_heap;
  auto mb = [](std::uint64_t bytes) { return std::round(bytes / 1e5) / 10; };  // MB, one decimal
  start_stats(j, o, thinning_of(s), s.smoothing_neighbours);
  j << "  \"regime\": \"" << (o.max_lag == 0 ? "exact" : "bounded") << "\",\n"
    << "  \"max_lag\": " << o.max_lag << ",\n"
    << "  \"horizon_depth\": " << o.horizon_depth.value_or(streaming::kDefaultHorizonDepth) << ",\n"
    << "  \"sample_spacing\": " << s.engine.sample_spacing << ",\n"
    << "  \"forced_decisions\": " << s.engine.forced_decisions << ",\n"
    << "  \"forced_seals\": " << s.engine.forced_seals << ",\n"
    << "  \"sealed_unfinished\": " << s.engine.sealed_unfinished << ",\n"
    << "  \"sealed_behind_surface\": " << s.engine.sealed_behind_surface << ",\n"
    << "  \"sealed_past_old_scaffolding\": " << s.engine.sealed_past_old_scaffolding << ",\n"
    << "  \"resealed\": " << s.engine.resealed << ",\n"
    << "  \"scaffold_inserted\": " << s.engine.scaffold_inserted << ",\n"
    << "  \"scaffold_removed\": " << s.engine.scaffold_removed << ",\n"
    << "  \"scaffold_refills_refused\": " << s.engine.scaffold_refills_refused << ",\n"
    << "  \"eviction_rebuilds\": " << s.engine.eviction_rebuilds << ",\n"
    << "  \"rebuilds_triangulated\": " << s.engine.rebuilds_triangulated << ",\n"
    << "  \"refinement_refused\": " << s.engine.refinement_refused << ",\n"
    << "  \"face_scaffold_inserted\": " << s.engine.face_scaffold_inserted << ",\n"
    << "  \"face_scaffold_refused\": " << s.engine.face_scaffold_refused << ",\n"
    << "  \"points_read\": " << s.engine.points + s.points_dropped << ",\n"
    << "  \"points_dropped\": " << s.points_dropped << ",\n"
    << "  \"duplicates_merged\": " << s.engine.duplicates_merged << ",\n"
    << "  \"nested_passes\": " << s.engine.nested_passes << ",\n"
    << "  \"nested_points\": " << s.engine.nested_points << ",\n"
    << "  \"slices\": " << s.engine.slices << ",\n"
    << "  \"patches\": " << s.patches << ",\n"
    << "  \"vertices\": " << s.engine.vertices << ",\n"
    << "  \"final_cells\": " << s.engine.final_cells << ",\n"
    << "  \"triangles\": " << s.engine.triangles << ",\n"
    << "  \"thin_facets\": " << s.engine.thin_facets << ",\n"
    << "  \"bubble_triangles\": " << s.engine.bubble_triangles << ",\n"
    << "  \"bubble_sides\": " << s.engine.bubble_sides << ",\n"
    << "  \"sheet_fins\": " << s.engine.sheet_fins << ",\n"
    << "  \"sheet_parts\": " << s.engine.sheet_parts << ",\n"
    << "  \"sheet_part_facets\": " << s.engine.sheet_part_facets << ",\n"
    << "  \"rim_samples\": " << s.engine.rim_samples << ",\n"
    << "  \"hole_fillers\": " << s.engine.hole_fillers << ",\n"
    << noise_json("noise", s.engine.noise)
    << "  \"split_vertices\": " << s.split_vertices << ",\n"
    << "  \"untangled_edges\": " << s.untangled_edges << ",\n"
    << "  \"turned_sheets\": " << s.turned_sheets << ",\n"
    << "  \"smoothed_vertices\": " << s.smoothed_vertices << ",\n"
    << "  \"smoothing_held\": " << s.smoothing_held << ",\n"
    << "  \"smoothing_max_samples\": " << s.max_samples << ",\n"
    << "  \"retired_vertices\": " << s.engine.retired_vertices << ",\n"
    << "  \"evicted_vertices\": " << s.engine.evicted_vertices << ",\n"
    << "  \"peak_vertices\": " << s.engine.peak_vertices << ",\n"
    << "  \"peak_band\": {\"evictable\": " << s.engine.peak_evictable << ", \"unretired\": " << s.engine.peak_unretired
    << ", \"scaffolding\": " << s.engine.peak_scaffolding
    << ", \"held_by\": {\"cell_not_final\": " << s.engine.peak_held_by.cell_not_final
    << ", \"of_them_scaffolding\": " << s.engine.peak_held_by.scaffolding
    << ", \"of_them_behind_horizon\": " << s.engine.peak_held_by.behind_horizon
    << ", \"of_them_scaffolding_behind_horizon\": " << s.engine.peak_held_by.scaffolding_behind_horizon
    << ", \"cell_unswept\": " << s.engine.peak_held_by.cell_unswept
    << ", \"facet_undecided\": " << s.engine.peak_held_by.facet_undecided << "}},\n"
    << "  \"peak_cells\": " << s.engine.peak_cells << ",\n"
    << "  \"largest_rebuild_heap_mb\": {\"before\": " << mb(heap.before) << ", \"archived\": " << mb(heap.archived)
    << ", \"cleared\": " << mb(heap.cleared) << ", \"planned\": " << mb(heap.planned)
    << ", \"rebuilt\": " << mb(heap.rebuilt) << ", \"after\": " << mb(heap.after) << "},\n"
    << "  \"rho_searches\": {\"window\": " << s.engine.rho_window_answers << ", \"walks\": " << s.engine.rho_walks
    << ", \"kept_distances\": " << s.engine.rho_distances_kept << "},\n"
    << "  \"lag_slices\": {\"median\": " << s.engine.lag_median << ", \"max\": " << s.engine.lag_max << "},\n"
    << "  \"engine_seconds\": {\"insertion\": " << s.engine.seconds.insertion
    << ", \"convection\": " << s.engine.seconds.convection << ", \"refinement\": " << s.engine.seconds.refinement
    << ", \"scaffold_removal\": " << s.engine.seconds.scaffold_removal
    << ", \"sealing\": " << s.engine.seconds.sealing << ", \"retirement\": " << s.engine.seconds.retirement
    << ", \"eviction\": " << s.engine.seconds.eviction << "},\n"
    << "  \"sorted_runs\": " << s.sorted_runs << ",\n"
    << "  \"max_open_output_vertices\": " << s.max_open_vertices << ",\n"
    << "  \"seconds\": {\"first_pass\": " << s.first_pass_seconds << ", \"sort\": " << s.sort_seconds
    << ", \"stream\": " << s.stream_seconds
    << ", \"write\": " << s.write_seconds << ", \"total\": " << total_s << "},\n"
    << "  \"peak_rss_bytes\": " << tools::peak_rss_bytes() << "\n"
    << "}\n";
  save_text(o.stats_path, j.str());
}

/// Says so when the dropped thin facets outnumber the kept triangles: the input is most likely a
/// surface with boundaries, torn into small sheets (noise) or dropped whole (--closed).
void warn_if_open(const tools::CliOptions& o, std::uint64_t thin_dropped, std::uint64_t triangles) {
  if (o.open || o.mode == core::SurfaceMode::raw || thin_dropped <= triangles) return;
  std::fprintf(stderr,
               "warning: %llu thin facets were dropped, more than the %llu triangles kept: the input looks like "
               "a surface with boundaries; try --open\n",
               static_cast<unsigned long long>(thin_dropped), static_cast<unsigned long long>(triangles));
}

/// Warns when the noise is thicker than the sampling allows (core/noise_estimate.hpp), unless the
/// points were thinned: thinning a noise slab keeps points far apart across it as well, and the
/// deviation measured then is no guide.
void warn_if_thick_noise(const Thinning& thinning, const core::NoiseEstimate& e) {
  if (thinning.spacing > 0 || !core::thick_noise(e)) return;
  std::fprintf(stderr,
               "warning: the noise looks thicker than half the sample spacing (deviation about %.3g, spacing about "
               "%.3g): the surface may have handles or tears the sampled one does not; try --min-spacing %.3g "
               "(twice the deviation; more if handles remain)\n",
               e.deviation, e.spacing, 2 * e.deviation);
}

int run_stream(const tools::CliOptions& o, core::MeshFormat format) {
  const auto start = Clock::now();
#ifdef __GLIBC__
  // The stream reads and writes on threads of their own (stream_file): one malloc arena for all
  // keeps their allocations in the heap the engine trims after each rebuild (1M: 255 MB against
  // 265 MB with an arena per thread).
  mallopt(M_ARENA_MAX, 1);
  // Blocks of 512 KB and more from the system, back to it when freed: the peak is set inside an
  // eviction's rebuild, whose plan and archive reuse the room that the steps before freed only
  // where it fits, and glibc's own threshold grows with the largest block freed (up to 32 MB),
  // so the heap kept every step's largest lists at once. Measured (triceratops scans in 50k
  // slices, the same files): 1M 224 -> 206 MB, 4M 284 -> 262 MB, the 1M evictions about 10%
  // longer; 128 KB: 1M 205 MB, its evictions 40% longer.
  mallopt(M_MMAP_THRESHOLD, 512 * 1024);
#endif
  tools::ProgressPrinter progress(!o.quiet);
  streaming::FileStreamOptions so;
  so.source = tools::slice_source_options(o, o.input);
  so.output = o.output;
  so.output_format = format;
  so.stream = tools::stream_options(o);
  so.stream.evict = o.evict;
  so.stream.refine = o.refine;
  so.stream.face_scaffolding = o.face_scaffolding;
  so.smooth = o.smooth;
  const streaming::FileStreamStats s = streaming::stream_file(
      so, [&](const core::Progress& p) { progress.report(p, "bytes"); },  // first pass, sort
      [&](const streaming::SliceProgress& p) {
        char detail[192];
        std::snprintf(detail, sizeof detail,
                      "  slice %llu, %llu patches, %llu triangles, band %llu vertices + %llu scaffolding, %llu MB",
                      static_cast<unsigned long long>(p.engine.slices), static_cast<unsigned long long>(p.patches),
                      static_cast<unsigned long long>(p.engine.triangles),
                      static_cast<unsigned long long>(p.engine.vertices),
                      static_cast<unsigned long long>(p.engine.scaffold_points),
                      static_cast<unsigned long long>(tools::rss_bytes() >> 20));
        progress.report({"stream", p.points_read, p.total_points}, "points", detail);
      });
  progress.end_line();
  if (!o.stats_path.empty()) write_stream_stats(o, s, seconds_since(start));
  warn_if_open(o, s.engine.thin_facets - s.engine.thin_kept, s.engine.triangles);
  report_thinning(o, thinning_of(s));
  warn_if_thick_noise(thinning_of(s), s.engine.noise);
  if (!o.quiet)
    std::fprintf(stderr, "%s: %llu points in %llu slices -> %llu triangles in %llu patches, %.2f s\n", o.output.c_str(),
                 static_cast<unsigned long long>(s.engine.points), static_cast<unsigned long long>(s.engine.slices),
                 static_cast<unsigned long long>(s.engine.triangles), static_cast<unsigned long long>(s.patches),
                 seconds_since(start));
  return 0;
}

int run(const tools::CliOptions& o) {
  const auto start = Clock::now();
  const core::MeshFormat format = o.output_format ? *o.output_format : core::mesh_format_for_path(o.output);
  tools::check_output_folder(o.output);
  if (o.stream) return run_stream(o, format);
#ifdef __GLIBC__
  // In-core, the extraction's arrays (tens of MB for a million triangles, each step its own) come
  // from the heap and stay there once freed, for the next step: from the system (mmap) each was
  // faulted in again page by page (1M shark scan: extraction 8.3 s against 5.0 to 5.9 s, 70 MB
  // more peak RSS). The stream keeps the system's default: its memory is trimmed to its band.
  // One arena for all threads, so that what the feed's thread frees (the thinning's or the
  // denoising's, reconstruct(feed)) serves the later steps too (100k triceratops scan at 0.05%:
  // 125 MB against 113 MB).
  mallopt(M_MMAP_MAX, 0);
  mallopt(M_TRIM_THRESHOLD, std::numeric_limits<int>::max());
  mallopt(M_ARENA_MAX, 1);
  // Huge pages for the heap the run grows into (the triangulation's blocks above all): the 1M
  // triceratops scans' page faults 157,000 -> under 1,000, total 3% to 15% less (A/B runs, the same
  // files), peak RSS 7 MB more. As much room as 64 bytes a byte of input (about 1 KB a point in a
  // binary PLY; a run holds 600 to 700 bytes a point), at most 1.75 GiB: freed, a larger block would
  // pass the trim threshold above and go back to the system, unmarked.
  if (o.huge_pages) {
    constexpr std::uintmax_t kMostHugeBytes = std::uintmax_t{7} << 28;  // 1.75 GiB
    std::error_code ec;
    const std::uintmax_t input_bytes = std::filesystem::file_size(o.input, ec);
    if (!ec) tools::ask_huge_pages(static_cast<std::size_t>(std::min(64 * input_bytes, kMostHugeBytes)));
  }
#endif

  tools::ProgressPrinter progress(!o.quiet);
  auto t0 = Clock::now();
  Thinning thinning;
  Input input = read_points(o, progress, thinning);
  // Thinned as they come, the points dropped are counted once the feed is done.
  const bool thinned_by_feed = input.feed && thinning.spacing > 0;
  if (!thinned_by_feed) report_thinning(o, thinning);
  double read_s = seconds_since(t0);

  core::ReconstructionOptions options = tools::reconstruction_options(o);
  options.plug_tunnels = o.plug_tunnels;
  options.smoothing_neighbours = streaming::smoothing_neighbours(o.mode, o.smooth, thinning.decision);
  if (options.smoothing_neighbours > 0) options.smoothing_radius = core::smoothing_radius(thinning.spacing);
  options.progress = [&](const core::Progress& p) {
    progress.report(p, std::string(p.stage) == "convection" ? "cells" : "points");
  };
  core::Reconstruction result =
      input.feed ? core::reconstruct(*input.feed, options) : core::reconstruct(input.batch.points, options);
  if (input.feed) {
    read_s += result.stats.feed_wait_seconds;  // the denoising the triangulation waited for
    take_decision(input.feed->source(), thinning);  // the points dropped, now all counted
    if (thinned_by_feed) report_thinning(o, thinning);
  }
  progress.note("convection done: " + std::to_string(result.stats.triangles) + " triangles");

  t0 = Clock::now();
  core::write_mesh(o.output, result.mesh, format);
  const double write_s = seconds_since(t0);
  if (!o.stats_path.empty()) write_stats(o, result, thinning, read_s, write_s, seconds_since(start));
  warn_if_open(o, result.stats.thin_facets - result.stats.thin_kept, result.stats.triangles);
  warn_if_thick_noise(thinning, result.stats.noise);
  if (!o.quiet)
    std::fprintf(stderr, "%s: %llu points (%llu duplicates merged) -> %llu triangles, %.2f s\n",
                 o.output.c_str(), static_cast<unsigned long long>(result.stats.input_points),
                 static_cast<unsigned long long>(result.stats.duplicates_merged),
                 static_cast<unsigned long long>(result.stats.triangles), seconds_since(start));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  tools::CliOptions options;
  try {
    options = tools::parse_cli(argc, argv);
  } catch (const tools::UsageError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  }
  if (options.help) {
    std::fputs(tools::help_text().c_str(), stdout);
    return 0;
  }
  if (options.version) {
    std::puts("convect 0.1.0");
    return 0;
  }
  return tools::run_reporting_errors([&] { return run(options); });
}
