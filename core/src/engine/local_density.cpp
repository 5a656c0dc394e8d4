#include "convect/core/local_density.hpp"

#include <algorithm>
#include <iterator>

namespace convect::core {

double KthNeighborSquaredDistance::operator()(const Delaunay& dt, Vertex_handle v) {
  const Point& p = v->point();
  heap_.clear();
  seen_.clear();
  seen_.push_back(v);
  auto greater = [](const Candidate& a, const Candidate& b) { return a.squared_distance > b.squared_distance; };
  auto push_neighbors = [&](Vertex_handle of) {
    adjacent_.clear();
    dt.finite_adjacent_vertices(of, std::back_inserter(adjacent_));
    for (Vertex_handle w : adjacent_) {
      if (std::find(seen_.begin(), seen_.end(), w) != seen_.end()) continue;
      seen_.push_back(w);
      heap_.push_back({CGAL::squared_distance(p, w->point()), w});
      std::push_heap(heap_.begin(), heap_.end(), greater);
    }
  };
  push_neighbors(v);
  double last = 0;
  for (int popped = 0; popped < k_ && !heap_.empty(); ++popped) {
    std::pop_heap(heap_.begin(), heap_.end(), greater);
    Candidate nearest = heap_.back();
    heap_.pop_back();
    last = nearest.squared_distance;
    if (popped + 1 < k_) push_neighbors(nearest.vertex);
  }
  return last;
}

}  // namespace convect::core
