#include "streaming_density.hpp"

#include <cmath>

namespace convect::streaming {

std::optional<double> StreamingDensity::squared_rho(core::Vertex_handle v) {
  double& cached = v->info().squared_rho;
  if (!std::isnan(cached)) return cached;
  int found = 0;
  const double r2 = nearest_.kth_other_squared_distance(v, k_, found);
  // With fewer than k other points loaded, a later point is the k-th nearest, wherever it falls.
  if (found < k_ ? !future_.empty() : !future_.farther_than(v->point(), r2)) return std::nullopt;
  cached = r2;
  return cached;
}

}  // namespace convect::streaming
