#pragma once
// The k-th nearest neighbour of a vertex among the samples of a Delaunay triangulation, by a
// best-first walk of the Delaunay graph: the i-th nearest neighbour of v is a Delaunay neighbour
// of v or of one of its i-1 nearest ones. It gives rho(v) of paper 000 section 3.5 without a
// separate search structure (streaming: over the points loaded so far; nested passes: the k
// nearest neighbours of an unreached point).
#include <vector>

#include "convect/core/delaunay.hpp"

namespace convect::core {

class DelaunayKNearest {
 public:
  explicit DelaunayKNearest(const Delaunay& dt) : dt_(dt) {}

  /// The squared distance from v to its k-th nearest other sample (scaffolding points are walked
  /// through, not counted; distances by local_density.hpp's formula). `found` receives
  /// min(k, number of other samples reachable); with fewer than k, the farthest found.
  double kth_other_squared_distance(Vertex_handle v, int k, int& found);
  /// The samples the last call counted, nearest first.
  const std::vector<Vertex_handle>& nearest() const { return nearest_; }

 private:
  struct Candidate {
    double squared_distance;
    Vertex_handle vertex;
  };
  const Delaunay& dt_;
  std::vector<Candidate> heap_;
  std::vector<Vertex_handle> seen_, adjacent_, nearest_;
};

}  // namespace convect::core
