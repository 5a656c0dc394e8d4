#include "streaming_density.hpp"

#include <algorithm>
#include <cmath>

#include "convect/core/local_density.hpp"

namespace convect::streaming {
namespace {

core::KNearest::Coords coords(const core::Point& p) { return {p.x(), p.y(), p.z()}; }

}  // namespace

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
  const std::vector<double>& d = nearest_distances(v);
  const int found = static_cast<int>(d.size());
  const double r2 = d.empty() ? 0 : d.back();
  // With fewer than k other points loaded, a later point is the k-th nearest, wherever it falls.
  if (found < k_ ? !future_.empty() : !future_.farther_than(v->point(), r2)) {
    v->info().rho_pending_at = slice_;
    return std::nullopt;
  }
  cached = r2;
  evicted_.erase(v->info().id);
  return cached;
}

void StreamingDensity::keep_leaving_neighbours(const std::function<bool(core::Vertex_handle)>& leaving) {
  int found = 0;
  for (auto v = dt_.finite_vertices_begin(); v != dt_.finite_vertices_end(); ++v) {
    if (v->info().scaffold || !std::isnan(v->info().squared_rho)) continue;
    if (leaving(v)) {
      evicted_.erase(v->info().id);
      continue;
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
