#include "convect/core/delaunay_k_nearest.hpp"

#include <algorithm>
#include <iterator>

#include "convect/core/local_density.hpp"

namespace convect::core {
namespace {

KNearest::Coords coords(const Point& p) { return {p.x(), p.y(), p.z()}; }

}  // namespace

double DelaunayKNearest::kth_other_squared_distance(Vertex_handle v, int k, int& found) {
  const KNearest::Coords p = coords(v->point());
  heap_.clear();
  nearest_.clear();
  seen_.assign(1, v);
  auto greater = [](const Candidate& a, const Candidate& b) { return a.squared_distance > b.squared_distance; };
  auto push_neighbors = [&](Vertex_handle of) {
    adjacent_.clear();
    dt_.finite_adjacent_vertices(of, std::back_inserter(adjacent_));
    for (Vertex_handle w : adjacent_) {
      if (std::find(seen_.begin(), seen_.end(), w) != seen_.end()) continue;
      seen_.push_back(w);
      heap_.push_back({squared_distance(p, coords(w->point())), w});
      std::push_heap(heap_.begin(), heap_.end(), greater);
    }
  };
  push_neighbors(v);
  double last = 0;
  for (found = 0; found < k && !heap_.empty();) {
    std::pop_heap(heap_.begin(), heap_.end(), greater);
    const Candidate nearest = heap_.back();
    heap_.pop_back();
    if (nearest.vertex->info().scaffold) {  // not a sample: looked through, not counted
      push_neighbors(nearest.vertex);
      continue;
    }
    last = nearest.squared_distance;
    nearest_.push_back(nearest.vertex);
    if (++found < k) push_neighbors(nearest.vertex);
  }
  return last;
}

}  // namespace convect::core
