#pragma once
// Local sampling density (paper 000 section 3.5): rho(v), the distance from a vertex to its k-th
// nearest other distinct input point.
#include <vector>

#include "convect/core/delaunay.hpp"

namespace convect::core {

/// Computes rho(v)^2 by a best-first walk of the Delaunay graph: the i-th nearest neighbour of v is
/// a Delaunay neighbour of v or of one of its i-1 nearest neighbours, so popping the closest
/// candidate k times gives the k-th nearest squared distance. When fewer than k other vertices
/// exist, returns the squared distance to the farthest one. Reuses the caller's scratch buffers.
class KthNeighborSquaredDistance {
 public:
  explicit KthNeighborSquaredDistance(int k) : k_(k) {}
  double operator()(const Delaunay& dt, Vertex_handle v);

 private:
  struct Candidate {
    double squared_distance;
    Vertex_handle vertex;
  };
  int k_;
  std::vector<Candidate> heap_;
  std::vector<Vertex_handle> seen_;
  std::vector<Vertex_handle> adjacent_;
};

}  // namespace convect::core
