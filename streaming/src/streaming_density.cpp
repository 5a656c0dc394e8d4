#include "streaming_density.hpp"

#include <algorithm>
#include <cmath>

#include "convect/core/local_density.hpp"

namespace convect::streaming {
namespace {

core::KNearest::Coords coords(const core::Point& p) { return {p.x(), p.y(), p.z()}; }

double coord(const core::KNearest::Coords& p, Axis a) { return p[static_cast<int>(a)]; }

}  // namespace

void StreamingDensity::next_slice(const std::vector<core::Vertex_handle>& fresh, double bound) {
  ++slice_;
  bounds_.push_back(bound);
  if (bounds_.size() > kWindowSlices) {
    window_floor_ = bounds_.front();
    bounds_.erase(bounds_.begin());
  }
  // The floor only rises: a point dropped earlier lies below it too.
  window_points_.erase(std::remove_if(window_points_.begin(), window_points_.end(),
                                      [&](const core::KNearest::Coords& p) { return coord(p, axis_) < window_floor_; }),
                       window_points_.end());
  for (core::Vertex_handle v : fresh)
    if (!v->info().scaffold && coord(coords(v->point()), axis_) >= window_floor_) window_points_.push_back(coords(v->point()));
  window_ = window_points_.size() > std::size_t(k_) ? std::make_unique<core::KNearest>(window_points_) : nullptr;
}

const std::vector<double>& StreamingDensity::nearest_distances(core::Vertex_handle v) {
  int found = 0;
  nearest_.kth_other_squared_distance(v, k_, found);
  distances_.clear();
  for (core::Vertex_handle w : nearest_.nearest())
    distances_.push_back(core::squared_distance(coords(v->point()), coords(w->point())));
  auto kept = evicted_.find(v->info().id);
  if (kept != evicted_.end()) distances_.insert(distances_.end(), kept->second.begin(), kept->second.end());
  std::sort(distances_.begin(), distances_.end());
  if (distances_.size() > std::size_t(k_)) distances_.resize(k_);
  return distances_;
}

std::optional<double> StreamingDensity::squared_rho(core::Vertex_handle v) {
  double& cached = v->info().squared_rho;
  if (!std::isnan(cached)) return cached;
  if (v->info().rho_pending_at == slice_) return std::nullopt;
  const core::KNearest::Coords q = coords(v->point());
  const double room = coord(q, axis_) - window_floor_;
  int found = 0;
  double r2 = 0;
  if (window_ && room >= 0) r2 = window_->kth_other_squared_distance(q, k_);
  if (window_ && room >= 0 && r2 < room * room * (1 - 1e-9)) {
    found = k_;  // every sample outside the window is farther than room
    ++window_answers_;
  } else {
    ++walks_;
    const std::vector<double>& d = nearest_distances(v);
    found = static_cast<int>(d.size());
    r2 = d.empty() ? 0 : d.back();
  }
  // With fewer than k other points loaded, a later point is the k-th nearest, wherever it falls.
  if (found < k_ ? !future_.empty() : !future_.farther_than(v->point(), r2)) {
    v->info().rho_pending_at = slice_;
    v->info().squared_rho_now = found < k_ ? std::numeric_limits<float>::infinity() : static_cast<float>(r2);
    return std::nullopt;
  }
  cached = r2;
  evicted_.erase(v->info().id);
  return cached;
}

double StreamingDensity::squared_rho_now(core::Vertex_handle v) {
  if (const std::optional<double> r = squared_rho(v)) return *r;
  return v->info().squared_rho_now;
}

void StreamingDensity::keep_leaving_neighbours(const std::function<bool(core::Vertex_handle)>& leaving) {
  // A leaving point farther from v than v's k-th nearest over the points loaded is never among
  // its final k nearest: no search for a vertex that far above every leaving one. That distance
  // is at most squared_rho_now, and before v's first search (the slice just loaded: every walk
  // at 1M) at most the window's k-th nearest, over some of the points loaded.
  double top = -std::numeric_limits<double>::infinity();
  for (auto v = dt_.finite_vertices_begin(); v != dt_.finite_vertices_end(); ++v)
    if (leaving(v)) top = std::max(top, coord(coords(v->point()), axis_));
  int found = 0;
  for (auto v = dt_.finite_vertices_begin(); v != dt_.finite_vertices_end(); ++v) {
    if (v->info().scaffold || !std::isnan(v->info().squared_rho)) continue;
    if (leaving(v)) {
      evicted_.erase(v->info().id);
      continue;
    }
    const core::KNearest::Coords q = coords(v->point());
    const double gap = coord(q, axis_) - top;
    if (gap > 0) {
      double reach = v->info().squared_rho_now;
      if (std::isinf(reach) && window_ && coord(q, axis_) >= window_floor_) reach = window_->kth_other_squared_distance(q, k_);
      if (gap * gap > reach * (1 + 1e-6)) continue;  // float's rounding
    }
    nearest_.kth_other_squared_distance(v, k_, found);
    if (std::none_of(nearest_.nearest().begin(), nearest_.nearest().end(), leaving)) continue;
    std::vector<double>& kept = evicted_[v->info().id];
    for (core::Vertex_handle w : nearest_.nearest())
      if (leaving(w)) {
        kept.push_back(core::squared_distance(coords(v->point()), coords(w->point())));
        ++kept_distances_;
      }
    std::sort(kept.begin(), kept.end());
    if (kept.size() > std::size_t(k_)) kept.resize(k_);
  }
}

}  // namespace convect::streaming
