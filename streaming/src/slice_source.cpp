#include "convect/streaming/slice_source.hpp"

#include <chrono>
#include <cmath>
#include <deque>
#include <filesystem>
#include <optional>
#include <sstream>
#include <tuple>

#include "convect/core/error.hpp"
#include "convect/streaming/external_sort.hpp"
#include "plane_projection.hpp"
#include "spacing_filter.hpp"
#include "convect/core/stopwatch.hpp"

namespace convect::streaming {
namespace {

using core::Clock;
using core::seconds_since;
constexpr std::size_t kBatch = 1u << 16;

const char* axis_name(Axis a) { return a == Axis::x ? "x" : a == Axis::y ? "y" : "z"; }

std::string format(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

/// First pass over the points in file order: their bounding box, count, and whether they are sorted.
Box scan(const SliceSourceOptions& o, const PointSource& in_file_order, std::uint64_t& count, bool& sorted) {
  std::vector<core::Vec3> batch;
  Box b{{INFINITY, INFINITY, INFINITY}, {-INFINITY, -INFINITY, -INFINITY}};
  double last = -INFINITY;
  count = 0;
  sorted = true;
  while (in_file_order(batch, kBatch) > 0) {
    for (const core::Vec3& p : batch) {
      const double c = coordinate(p, o.axis);
      sorted = sorted && c >= last;
      last = c;
      b.min = {std::min(b.min.x, p.x), std::min(b.min.y, p.y), std::min(b.min.z, p.z)};
      b.max = {std::max(b.max.x, p.x), std::max(b.max.y, p.y), std::max(b.max.z, p.z)};
      ++count;
    }
  }
  if (count == 0) throw core::InputError(o.input, "", "no points");
  return b;
}

}  // namespace

struct SliceSource::State {
  SliceSourceOptions options;
  Box bounds;
  std::uint64_t total = 0, read = 0, runs = 0;
  double first_pass_seconds = 0, sort_seconds = 0;
  std::unique_ptr<ExternalSort> sorter;
  PointSource in_file_order;  // without `sorter`
  core::PointBatch batch;
  std::vector<std::uint32_t> positions;  // file positions of a sorted batch
  std::size_t at = 0;                    // next point of `batch`
  double band_top = -INFINITY;           // slice_thickness: the current slice holds points below it
  double last = -INFINITY;               // the previous point's coordinate, to catch an unsorted file
  bool done = false;
  bool sent_first = false;               // next() was called before
  std::optional<SpacingFilter> spacing;  // min_spacing > 0
  double min_spacing = 0;
  std::optional<AutomaticSpacing> decision;
  std::optional<PlaneProjection> projection;  // denoise_neighbours > 0
  bool done_reading = false;                  // the file's last point has gone into `projection`
  double denoise_radius = 0;
  int denoise_neighbours = 0;
  std::uint64_t dropped = 0;
  /// The point after the current slice's last, read to find that the slice ends.
  std::optional<std::pair<core::Vec3, std::uint32_t>> peeked;
  /// Batches read ahead to decide the spacing, with their positions.
  std::deque<std::pair<std::vector<core::Vec3>, std::vector<std::uint32_t>>> ahead;

  /// The next batch of the file (or of its sort) into `points` (and `at_positions` when sorted).
  bool next_batch(std::vector<core::Vec3>& points, std::vector<std::uint32_t>& at_positions) {
    if (sorter) return sorter->read(points, at_positions, kBatch) > 0;
    return in_file_order(points, kBatch) > 0;
  }
  bool refill() {
    at = 0;
    if (ahead.empty()) return next_batch(batch.points, positions);
    batch.points = std::move(ahead.front().first);
    positions = std::move(ahead.front().second);
    ahead.pop_front();
    return true;
  }
  /// The next point of the file in sweep order and its position; false at its end. Throws
  /// core::InputError where the file, given a box, is not sorted.
  bool next_read(core::Vec3& p, std::uint32_t& position) {
    if (at == batch.points.size() && !refill()) return false;
    p = batch.points[at];
    const double c = coordinate(p, options.axis);
    if (c < last)
      throw core::InputError(options.input, "point " + std::to_string(read),
                             std::string("not sorted along ") + axis_name(options.axis) + ": " + format(c) + " follows " +
                                 format(last) +
                                 " (a file streamed with a given bounding box must be sorted; without one it is sorted out of core)");
    // The engine checks the box it is given, which denoising grows: a point outside the box the
    // user gave is caught here.
    if (projection && options.bounds && !inside(p, *options.bounds))
      throw core::InputError(options.input, "point " + std::to_string(read),
                             "(" + format(p.x) + ", " + format(p.y) + ", " + format(p.z) +
                                 ") lies outside the given bounding box");
    last = c;
    position = sorter ? positions[at] : static_cast<std::uint32_t>(read);
    ++at;
    ++read;
    return true;
  }
  /// The next point to send (projected when denoising) and its position, before thinning.
  bool next_point(core::Vec3& p, std::uint32_t& position) {
    if (!projection) return next_read(p, position);
    while (!projection->pop(p, position)) {
      if (next_read(p, position)) {
        projection->push(p, position);
      } else if (!done_reading) {
        done_reading = true;
        projection->finish();
      } else {
        return false;
      }
    }
    return true;
  }
  /// Reads the first kAutomaticSpacingSamples points along the axis, and the ties of the last,
  /// into `ahead` and measures the noise on them.
  core::NoiseEstimate read_first(Axis axis) {
    std::vector<core::Vec3> first;
    std::vector<core::Vec3> points;
    std::vector<std::uint32_t> at_positions;
    bool past = false;  // a point above the last one of the first points was read
    while (!past && next_batch(points, at_positions)) {
      for (const core::Vec3& p : points) {
        if (first.size() >= kAutomaticSpacingSamples && coordinate(p, axis) > coordinate(first[kAutomaticSpacingSamples - 1], axis)) {
          past = true;
          break;
        }
        first.push_back(p);
      }
      ahead.emplace_back(std::move(points), std::move(at_positions));
      points = {};
      at_positions = {};
    }
    return noise_of_first(std::move(first));
  }
};

SliceSource::SliceSource(const SliceSourceOptions& o, const core::ProgressCallback& progress)
    : SliceSource(o, nullptr, progress) {}

SliceSource::SliceSource(const SliceSourceOptions& o, std::shared_ptr<const std::vector<core::Vec3>> read,
                         const core::ProgressCallback& progress)
    : state_(std::make_unique<State>()) {
  if (o.slice_thickness == 0 && o.slice_points == 0) throw core::InvalidInput("slice size must be positive");
  if (!(o.slice_thickness >= 0) || !std::isfinite(o.slice_thickness))
    throw core::InvalidInput("slice thickness must be a finite number >= 0");
  if (!(o.min_spacing >= 0) || !std::isfinite(o.min_spacing))
    throw core::InvalidInput("min spacing must be a finite number >= 0");
  State& s = *state_;
  if (o.automatic_spacing && o.min_spacing != 0) throw core::InvalidInput("min spacing is both given and automatic");
  s.options = o;
  s.min_spacing = o.min_spacing;
  // The points in file order: those given, else the file's (with the header's count, where it
  // has one, for the total when a given box skips the first pass).
  std::uint64_t declared = read ? read->size() : 0;
  auto in_file_order = [&](const char* stage, const core::ProgressCallback& bytes) {
    if (read) return memory_points(read);
    auto reader = core::open_point_reader(o.input, o.input_format);
    declared = reader->declared_count().value_or(0);
    return file_points(std::move(reader), stage, bytes);
  };
  auto t0 = Clock::now();
  bool sorted = true;
  s.bounds = o.bounds ? *o.bounds : scan(o, in_file_order("first pass", progress), s.total, sorted);
  s.first_pass_seconds = seconds_since(t0);
  t0 = Clock::now();
  if (sorted) {
    s.in_file_order = in_file_order("read", {});
    if (o.bounds) s.total = declared;
  } else {
    s.sorter = std::make_unique<ExternalSort>(in_file_order("sort", progress), o.axis,
                                              o.tmp_dir.empty() ? default_sort_folder() : o.tmp_dir,
                                              o.memory_limit_bytes);
    s.runs = s.sorter->runs();
  }
  s.sort_seconds = seconds_since(t0);
  const int given = o.denoise_neighbours.value_or(0);
  if (o.automatic_spacing || given > 0) {
    const core::NoiseEstimate estimate = s.read_first(o.axis);
    if (o.automatic_spacing) {
      // Denoised points need no thinning: the projection takes the noise band in.
      s.decision = given > 0 ? AutomaticSpacing{estimate, 0, given} : automatic_spacing(estimate, !o.denoise_neighbours);
      s.min_spacing = s.decision->spacing;
    }
    const int neighbours = s.decision ? s.decision->denoise : given;
    if (neighbours > 0) {
      if (!(estimate.spacing > 0))
        throw core::InputError(o.input, "", "too few points to measure the sample spacing the denoising needs");
      s.denoise_radius = kDenoiseRadiusSpacings * estimate.spacing;
      s.projection.emplace(neighbours, s.denoise_radius, kDenoiseSpreadDeviations * estimate.deviation, o.axis,
                         o.denoise_threads);
      s.denoise_neighbours = neighbours;
      const double r = s.denoise_radius;
      s.bounds = {{s.bounds.min.x - r, s.bounds.min.y - r, s.bounds.min.z - r},
                  {s.bounds.max.x + r, s.bounds.max.y + r, s.bounds.max.z + r}};
    }
  }
  if (s.min_spacing > 0) s.spacing.emplace(s.min_spacing, o.axis);
}

SliceSource::~SliceSource() = default;

bool SliceSource::next(Slice& out) {
  State& s = *state_;
  const SliceSourceOptions& o = s.options;
  out.points.clear();
  out.ids.clear();
  if (s.done) return false;
  // Whoever takes the slices waits for the first: until it is out the denoising has both cores
  // (the 1M triceratops scan at 0.05%, in-core: its read, with that wait, 0.5 -> 0.4 s). The
  // projection runs only in here, so the count set for a call holds for its rounds.
  if (s.projection) s.projection->set_threads(s.sent_first ? o.denoise_threads : 2);
  s.sent_first = true;
  core::Vec3 p;
  std::uint32_t position = 0;
  for (;;) {
    if (s.peeked) {
      std::tie(p, position) = *s.peeked;
      s.peeked.reset();
    } else if (!s.next_point(p, position)) {
      break;
    }
    const double c = coordinate(p, o.axis);
    if (o.slice_thickness > 0) {
      if (s.band_top == -INFINITY) s.band_top = c + o.slice_thickness;
      if (c >= s.band_top) {
        out.next_lower_bound = s.band_top;
        s.band_top += o.slice_thickness * std::floor((c - s.band_top) / o.slice_thickness + 1);
        if (!(s.band_top > c))  // the thickness is lost in the coordinate's rounding there
          throw core::InvalidInput("slice thickness " + format(o.slice_thickness) +
                                   " is below the precision of the coordinates near " + format(c));
        s.peeked.emplace(p, position);
        return true;  // p opens the next slice
      }
    }
    if (s.spacing && !s.spacing->keep(p)) {
      ++s.dropped;
      continue;
    }
    out.points.push_back(p);
    if (s.sorter || s.spacing || s.projection) out.ids.push_back(position);
    if (o.slice_thickness == 0 && out.points.size() == o.slice_points) {
      out.next_lower_bound = c;  // no later point lies below c
      return true;
    }
  }
  s.done = true;
  if (s.read == 0) throw core::InputError(o.input, "", "no points");
  if (out.points.empty()) return false;
  out.next_lower_bound = coordinate(out.points.back(), o.axis);
  return true;
}

const Box& SliceSource::bounds() const { return state_->bounds; }
std::uint64_t SliceSource::total_points() const { return state_->total; }
std::uint64_t SliceSource::points_read() const { return state_->read; }
std::uint64_t SliceSource::points_dropped() const { return state_->dropped; }
double SliceSource::denoise_radius() const { return state_->denoise_radius; }
int SliceSource::denoise_neighbours() const { return state_->denoise_neighbours; }
double SliceSource::min_spacing() const { return state_->min_spacing; }
const std::optional<AutomaticSpacing>& SliceSource::spacing_decision() const { return state_->decision; }
std::uint64_t SliceSource::sorted_runs() const { return state_->runs; }
double SliceSource::first_pass_seconds() const { return state_->first_pass_seconds; }
double SliceSource::sort_seconds() const { return state_->sort_seconds; }

}  // namespace convect::streaming
