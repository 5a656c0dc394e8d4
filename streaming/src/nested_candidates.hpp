#pragma once
// Nested components streamed (paper 000, end of section 3.5; core/nested_passes.hpp): a pass
// hands on to the next the samples it leaves unreached most of whose k nearest samples are
// unreached too. A sample's own status is final when it retires (its cells are final and swept or
// sealed); the test needs its k nearest to be final as well (no later point can come closer, as
// for rho) and so is each one's status: reached as soon as a swept cell has it, unreached once it
// retires without one. Until then the sample waits here, in the triangulation, while its
// neighbours may be evicted: each leaving neighbour among its current k nearest leaves its
// distance and status behind (later points only come closer, so no other leaving point can be
// among the final k nearest), and the test stays that of the in-core pass.
#include <cstdint>
#include <functional>
#include <unordered_map>
#include <utility>
#include <vector>

#include "convect/core/delaunay.hpp"
#include "convect/core/delaunay_k_nearest.hpp"
#include "future_region.hpp"

namespace convect::streaming {

class NestedCandidates {
 public:
  enum class Status { reached, unreached, unknown };
  using StatusOf = std::function<Status(core::Vertex_handle)>;

  NestedCandidates(const core::Delaunay& dt, int k, const FutureRegion& future) : nearest_(dt), k_(k), future_(future) {}

  /// A sample that retired unreached: it waits for its test.
  void add(core::Vertex_handle v) { waiting_.push_back(v); }
  const std::vector<core::Vertex_handle>& waiting() const { return waiting_; }
  /// The triangulation was rebuilt: the handles are gone, add() the waiting samples again.
  void forget_handles() { waiting_.clear(); }

  /// Before the vertices for which leaving(v) leave the triangulation (none of them waiting).
  void keep_leaving_neighbours(const std::function<bool(core::Vertex_handle)>& leaving, const StatusOf& status);

  /// Tests every waiting sample whose k nearest and their statuses are final; `decided(v, nested)`
  /// receives each, with whether it goes on to the next pass. The others keep waiting.
  void decide(const StatusOf& status, const std::function<void(core::Vertex_handle, bool)>& decided);

 private:
  struct Neighbour {
    double squared_distance;
    Status status;  // final for a neighbour that left; unknown: ask status() (it is still here)
    core::Vertex_handle vertex;
  };
  /// The k nearest samples of v now (walked, and those kept when they left), nearest first.
  const std::vector<Neighbour>& nearest(core::Vertex_handle v);

  core::DelaunayKNearest nearest_;
  int k_;
  const FutureRegion& future_;
  std::vector<core::Vertex_handle> waiting_;
  /// By vertex id: the neighbours among its k nearest that left, with their final status.
  std::unordered_map<std::uint32_t, std::vector<Neighbour>> left_;
  std::vector<Neighbour> neighbours_;
};

}  // namespace convect::streaming
