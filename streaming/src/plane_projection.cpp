#include "plane_projection.hpp"

#include <algorithm>
#include <cmath>
#include <future>
#include <tuple>

#include "convect/core/error.hpp"
#include "convect/core/local_density.hpp"
#include "convect/core/surface_smoothing.hpp"

namespace convect::streaming {
namespace {

/// Samples waiting for their neighbourhoods before a projection round: one k-d tree a round, so
/// rounds are few. The first rounds are smaller, each twice the last, so that the first samples
/// leave sooner (a 100k scan was all read before any left).
constexpr std::size_t kFirstRound = 1u << 10;
constexpr std::size_t kRound = 1u << 16;

}  // namespace

bool PlaneProjection::Later::operator()(const Sample& a, const Sample& b) const {
  return std::make_tuple(coordinate(a.p, axis), a.id) > std::make_tuple(coordinate(b.p, axis), b.id);
}

PlaneProjection::PlaneProjection(int neighbours, double radius, double max_spread, Axis axis, int threads)
    : neighbours_(neighbours), radius_(radius), max_spread_(max_spread), axis_(axis), round_(kFirstRound), out_(Later{axis}) {
  set_threads(threads);
  if (neighbours < 3 || neighbours > 64) throw core::InvalidInput("the denoising planes need 3 to 64 neighbours");
  if (!(radius > 0) || !std::isfinite(radius)) throw core::InvalidInput("the denoising radius must be positive");
  if (!(max_spread >= 0)) throw core::InvalidInput("the denoising planes' largest spread must be a number >= 0");
}

void PlaneProjection::set_threads(int threads) {
  if (threads < 1 || threads > 2) throw core::InvalidInput("the denoising runs on 1 or 2 threads");
  threads_ = threads;
}

void PlaneProjection::push(const core::Vec3& p, std::uint32_t id) {
  window_.push_back({p, id});
  if (window_.size() - unprojected_ < 2 * round_) return;
  project(false);
  round_ = std::min(2 * round_, kRound);
}

void PlaneProjection::finish() {
  finished_ = true;
  project(true);
}

bool PlaneProjection::pop(core::Vec3& p, std::uint32_t& id) {
  if (out_.empty()) return false;
  const Sample& top = out_.top();
  // A sample not projected yet, or one still to come, lands at most the radius below itself.
  if (!finished_) {
    const double lowest_next = along(unprojected_ < window_.size() ? window_[unprojected_].p : window_.back().p);
    if (along(top.p) > lowest_next - radius_) return false;
  }
  p = top.p;
  id = top.id;
  out_.pop();
  return true;
}

void PlaneProjection::project(bool all) {
  if (window_.empty()) return;
  // Every sample within the radius of those projected has arrived: the later ones lie at least
  // the radius further along the axis.
  const double last = along(window_.back().p);
  std::size_t end = unprojected_;
  while (end < window_.size() && (all || along(window_[end].p) < last - radius_)) ++end;
  if (end == unprojected_) return;
  const double from = along(window_[unprojected_].p) - radius_;
  std::vector<core::KNearest::Coords> near;
  for (const Sample& s : window_)
    if (along(s.p) >= from) near.push_back({s.p.x, s.p.y, s.p.z});
  const core::KNearest tree(std::move(near));
  // Each sample's plane is its own: on two threads, each finds one half.
  std::vector<core::Vec3> moved(end - unprojected_);
  auto project_range = [&](std::size_t lo, std::size_t hi) {
    for (std::size_t i = lo; i < hi; ++i) {
      const core::Vec3& p = window_[unprojected_ + i].p;
      const std::optional<core::PlaneFit> plane = core::fit_plane(core::nearest_within({&tree}, p, neighbours_, radius_));
      moved[i] = plane && plane->spread <= max_spread_ ? core::project(p, *plane) : p;
    }
  };
  const std::size_t half = threads_ == 2 ? moved.size() / 2 : moved.size();
  std::future<void> other;
  if (half < moved.size()) other = std::async(std::launch::async, project_range, half, moved.size());
  project_range(0, half);
  if (other.valid()) other.get();
  for (std::size_t i = 0; i < moved.size(); ++i) out_.push({moved[i], window_[unprojected_ + i].id});
  unprojected_ = end;
  // Those no later sample can have as a neighbour go.
  const double keep_from = along(unprojected_ < window_.size() ? window_[unprojected_].p : window_.back().p) - radius_;
  while (!window_.empty() && unprojected_ > 0 && along(window_.front().p) < keep_from) {
    window_.pop_front();
    --unprojected_;
  }
}

}  // namespace convect::streaming
