#pragma once
// rho(v) over the points loaded so far (paper 000 section 3.5), certified final once no later
// point can come closer than the current k-th nearest neighbour.
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <unordered_map>
#include <vector>

#include "convect/core/convection.hpp"
#include "convect/core/delaunay_k_nearest.hpp"
#include "convect/core/local_density.hpp"
#include "convect/streaming/stream_types.hpp"
#include "future_region.hpp"

namespace convect::streaming {

/// rho is looked up first in a kd-tree over the window: every sample loaded with a sweep
/// coordinate at least the bound declared kWindowSlices slices ago (evicted ones included). Its
/// answer is taken when the k-th nearest lies closer than the window's floor, so that no point
/// outside could be nearer: exact over every sample loaded, as in-core. Otherwise (a vertex below
/// the window, or a sparse neighbourhood) the Delaunay graph is walked, with the distances kept
/// at evictions; those are kept for the vertices alive then only, so the walk would miss an
/// evicted point among the k nearest of a vertex loaded after it left (not seen in the tests,
/// where streamed equals in-core).
class StreamingDensity : public core::DensitySource {
 public:
  static constexpr std::size_t kWindowSlices = 2;

  StreamingDensity(const core::Delaunay& dt, int k, const FutureRegion& future, Axis axis)
      : dt_(dt), nearest_(dt), k_(k), future_(future), axis_(axis) {}

  /// rho(v)^2 once final (cached on the vertex), nullopt before.
  std::optional<double> squared_rho(core::Vertex_handle v) override;
  /// The final rho(v)^2 if it is, else the k-th nearest squared distance over the points loaded
  /// now (kept from the last search, so once per slice as squared_rho).
  double squared_rho_now(core::Vertex_handle v) override;
  /// A slice was loaded (or the stream finished): a rho found not final may be final now. Until
  /// then the answer stands (scaffolding is looked through, and evictions keep the distances),
  /// so it is not searched again. `fresh` are the slice's new vertices (samples), `bound` its
  /// next lower bound.
  void next_slice(const std::vector<core::Vertex_handle>& fresh, double bound);
  /// The stream finished: no slice, no later point.
  void next_slice() { ++slice_; }

  /// Before the vertices for which leaving(v) leave the triangulation (eviction): each vertex that
  /// stays with a rho not final yet keeps its squared distances to those of its current k nearest
  /// that leave. Later points only come closer, so no other leaving point can be among its final
  /// k nearest, and rho stays exact.
  void keep_leaving_neighbours(const std::function<bool(core::Vertex_handle)>& leaving);
  /// How many such distances were kept so far.
  std::uint64_t kept_distances() const { return kept_distances_; }
  /// How many rho searches the window answered, and how many walked the triangulation.
  std::uint64_t window_answers() const { return window_answers_; }
  std::uint64_t walks() const { return walks_; }

 private:
  /// The squared distances from v to its k nearest samples now (the walk's, and those kept from
  /// evicted points), ascending.
  const std::vector<double>& nearest_distances(core::Vertex_handle v);

  const core::Delaunay& dt_;
  core::DelaunayKNearest nearest_;
  int k_;
  const FutureRegion& future_;
  Axis axis_;
  std::vector<double> bounds_;  // the last kWindowSlices bounds, oldest first
  double window_floor_ = -std::numeric_limits<double>::infinity();
  std::vector<core::KNearest::Coords> window_points_;
  std::unique_ptr<core::KNearest> window_;
  /// By vertex id: squared distances to evicted points among its k nearest when they left.
  std::unordered_map<std::uint32_t, std::vector<double>> evicted_;
  std::vector<double> distances_;
  std::uint64_t kept_distances_ = 0, window_answers_ = 0, walks_ = 0;
  std::uint32_t slice_ = 1;
};

}  // namespace convect::streaming
