#pragma once
// rho(v) over the points loaded so far (paper 000 section 3.5), certified final once no later
// point can come closer than the current k-th nearest neighbour.
#include <vector>

#include "convect/core/convection.hpp"
#include "convect/core/delaunay_k_nearest.hpp"
#include "future_region.hpp"

namespace convect::streaming {

class StreamingDensity : public core::DensitySource {
 public:
  StreamingDensity(const core::Delaunay& dt, int k, const FutureRegion& future) : nearest_(dt), k_(k), future_(future) {}

  /// rho(v)^2 once final (cached on the vertex), nullopt before.
  std::optional<double> squared_rho(core::Vertex_handle v) override;

 private:
  core::DelaunayKNearest nearest_;
  int k_;
  const FutureRegion& future_;
};

}  // namespace convect::streaming
