#include "nested_candidates.hpp"

#include <algorithm>

#include "convect/core/local_density.hpp"

namespace convect::streaming {
namespace {

core::KNearest::Coords coords(const core::Point& p) { return {p.x(), p.y(), p.z()}; }

}  // namespace

const std::vector<NestedCandidates::Neighbour>& NestedCandidates::nearest(core::Vertex_handle v) {
  int found = 0;
  nearest_.kth_other_squared_distance(v, k_, found);
  neighbours_.clear();
  for (core::Vertex_handle w : nearest_.nearest())
    neighbours_.push_back({core::squared_distance(coords(v->point()), coords(w->point())), Status::unknown, w});
  auto kept = left_.find(v->info().id);
  if (kept != left_.end()) neighbours_.insert(neighbours_.end(), kept->second.begin(), kept->second.end());
  std::stable_sort(neighbours_.begin(), neighbours_.end(),
                   [](const Neighbour& a, const Neighbour& b) { return a.squared_distance < b.squared_distance; });
  if (neighbours_.size() > std::size_t(k_)) neighbours_.resize(k_);
  return neighbours_;
}

void NestedCandidates::keep_leaving_neighbours(const std::function<bool(core::Vertex_handle)>& leaving,
                                               const StatusOf& status) {
  for (core::Vertex_handle v : waiting_) {
    std::vector<Neighbour> now = nearest(v);
    if (std::none_of(now.begin(), now.end(), [&](const Neighbour& n) { return n.vertex != nullptr && leaving(n.vertex); }))
      continue;
    std::vector<Neighbour>& kept = left_[v->info().id];
    kept.clear();
    for (const Neighbour& n : now) {
      if (n.vertex == nullptr) {
        kept.push_back(n);
      } else if (leaving(n.vertex)) {
        kept.push_back({n.squared_distance, status(n.vertex), nullptr});
      }
    }
  }
}

void NestedCandidates::decide(const StatusOf& status, const std::function<void(core::Vertex_handle, bool)>& decided) {
  std::size_t kept = 0;
  for (core::Vertex_handle v : waiting_) {
    const std::vector<Neighbour>& near = nearest(v);
    const int found = static_cast<int>(near.size());
    // With fewer than k other samples loaded, a later point is among the k nearest, wherever it falls.
    const bool final = found < k_ ? future_.empty() : future_.farther_than(v->point(), near.back().squared_distance);
    int unreached = 0;
    bool known = final;
    for (std::size_t i = 0; i < near.size() && known; ++i) {
      const Status s = near[i].vertex == nullptr ? near[i].status : status(near[i].vertex);
      known = s != Status::unknown;
      unreached += s == Status::unreached;
    }
    if (!known) {
      waiting_[kept++] = v;
      continue;
    }
    left_.erase(v->info().id);
    decided(v, 2 * unreached > found);
  }
  waiting_.resize(kept);
}

}  // namespace convect::streaming
