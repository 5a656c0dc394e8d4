#include "streaming_density.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>

#include "convect/core/local_density.hpp"

namespace convect::streaming {
namespace {

core::KNearest::Coords coords(const core::Point& p) { return {p.x(), p.y(), p.z()}; }

}  // namespace

std::optional<double> StreamingDensity::squared_rho(core::Vertex_handle v) {
  double& cached = v->info().squared_rho;
  if (!std::isnan(cached)) return cached;
  int found = 0;
  const double r2 = kth_nearest(v, found);
  // With fewer than k other points loaded, a later point is the k-th nearest, wherever it falls.
  if (found < k_ ? !future_.empty() : !future_.farther_than(v->point(), r2)) return std::nullopt;
  cached = r2;
  return cached;
}

double StreamingDensity::kth_nearest(core::Vertex_handle v, int& found) {
  const core::KNearest::Coords p = coords(v->point());
  heap_.clear();
  seen_.assign(1, v);
  auto greater = [](const Candidate& a, const Candidate& b) { return a.squared_distance > b.squared_distance; };
  auto push_neighbors = [&](core::Vertex_handle of) {
    adjacent_.clear();
    dt_.finite_adjacent_vertices(of, std::back_inserter(adjacent_));
    for (core::Vertex_handle w : adjacent_) {
      if (std::find(seen_.begin(), seen_.end(), w) != seen_.end()) continue;
      seen_.push_back(w);
      heap_.push_back({core::squared_distance(p, coords(w->point())), w});
      std::push_heap(heap_.begin(), heap_.end(), greater);
    }
  };
  push_neighbors(v);
  double last = 0;
  for (found = 0; found < k_ && !heap_.empty();) {
    std::pop_heap(heap_.begin(), heap_.end(), greater);
    const Candidate nearest = heap_.back();
    heap_.pop_back();
    if (nearest.vertex->info().scaffold) {  // not a sample: looked through, not counted
      push_neighbors(nearest.vertex);
      continue;
    }
    last = nearest.squared_distance;
    if (++found < k_) push_neighbors(nearest.vertex);
  }
  return last;
}

}  // namespace convect::streaming
