#pragma once
// rho(v) over the points loaded so far (paper 000 section 3.5), certified final once no later
// point can come closer than the current k-th nearest neighbour.
#include <cstdint>
#include <functional>
#include <unordered_map>
#include <vector>

#include "convect/core/convection.hpp"
#include "convect/core/delaunay_k_nearest.hpp"
#include "future_region.hpp"

namespace convect::streaming {

class StreamingDensity : public core::DensitySource {
 public:
  StreamingDensity(const core::Delaunay& dt, int k, const FutureRegion& future) : dt_(dt), nearest_(dt), k_(k), future_(future) {}

  /// rho(v)^2 once final (cached on the vertex), nullopt before.
  std::optional<double> squared_rho(core::Vertex_handle v) override;
  /// A slice was loaded (or the stream finished): a rho found not final may be final now. Until
  /// then the answer stands (scaffolding is looked through, and evictions keep the distances),
  /// so it is not searched again.
  void next_slice() { ++slice_; }

  /// Before the vertices for which leaving(v) leave the triangulation (eviction): each vertex that
  /// stays with a rho not final yet keeps its squared distances to those of its current k nearest
  /// that leave. Later points only come closer, so no other leaving point can be among its final
  /// k nearest, and rho stays exact.
  void keep_leaving_neighbours(const std::function<bool(core::Vertex_handle)>& leaving);
  /// How many such distances were kept so far.
  std::uint64_t kept_distances() const { return kept_distances_; }

 private:
  /// The squared distances from v to its k nearest samples now (the walk's, and those kept from
  /// evicted points), ascending.
  const std::vector<double>& nearest_distances(core::Vertex_handle v);

  const core::Delaunay& dt_;
  core::DelaunayKNearest nearest_;
  int k_;
  const FutureRegion& future_;
  /// By vertex id: squared distances to evicted points among its k nearest when they left.
  std::unordered_map<std::uint32_t, std::vector<double>> evicted_;
  std::vector<double> distances_;
  std::uint64_t kept_distances_ = 0;
  std::uint32_t slice_ = 1;
};

}  // namespace convect::streaming
