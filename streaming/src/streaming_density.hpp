#pragma once
// rho(v) over the points loaded so far (paper 000 section 3.5), certified final once no later
// point can come closer than the current k-th nearest neighbour.
#include <vector>

#include "convect/core/convection.hpp"
#include "future_region.hpp"

namespace convect::streaming {

class StreamingDensity : public core::DensitySource {
 public:
  StreamingDensity(const core::Delaunay& dt, int k, const FutureRegion& future) : dt_(dt), k_(k), future_(future) {}

  /// rho(v)^2 once final (cached on the vertex), nullopt before.
  std::optional<double> squared_rho(core::Vertex_handle v) override;

 private:
  /// The k-th nearest squared distance among the loaded points, by a best-first walk of the
  /// Delaunay graph: the i-th nearest neighbour of v is a Delaunay neighbour of v or of one of
  /// its i-1 nearest neighbours. Scaffolding points are walked through, not counted. `found` is
  /// min(k, number of other samples).
  double kth_nearest(core::Vertex_handle v, int& found);

  struct Candidate {
    double squared_distance;
    core::Vertex_handle vertex;
  };
  const core::Delaunay& dt_;
  int k_;
  const FutureRegion& future_;
  std::vector<Candidate> heap_;
  std::vector<core::Vertex_handle> seen_, adjacent_;
};

}  // namespace convect::streaming
