#pragma once
// Local sampling density (paper 000 section 3.5): rho(v), the distance from a point to its k-th
// nearest other distinct input point.
#include <array>
#include <cstdint>
#include <vector>

#include "convect/core/geometry_types.hpp"

namespace convect::core {

/// The squared distance used for rho everywhere (one formula, so that every caller rounds alike).
inline double squared_distance(const std::array<double, 3>& a, const std::array<double, 3>& b) {
  const double dx = a[0] - b[0], dy = a[1] - b[1], dz = a[2] - b[2];
  return dx * dx + dy * dy + dz * dz;
}

/// A static kd-tree over distinct points answering "squared distance to the k-th nearest other
/// point" exactly (distances compared in double, as computed from the coordinates).
class KNearest {
 public:
  using Coords = std::array<double, 3>;

  /// Builds the tree; `points` must be pairwise distinct (the triangulation's vertices).
  explicit KNearest(std::vector<Coords> points);

  /// The squared distance from `q`, one of the points, to its k-th nearest other point; when
  /// fewer than k other points exist, to the farthest one. k is in [1, 64].
  double kth_other_squared_distance(const Coords& q, int k) const;
  /// The k nearest points to `q` (q itself first when it is one of them), nearest first; of two
  /// at one distance, the lexicographically smaller first. All of them when fewer. k is in [0, 64].
  std::vector<Coords> nearest(const Coords& q, int k) const;

 private:
  void build(std::size_t lo, std::size_t hi);
  struct Best;
  void search(const Coords& q, std::size_t lo, std::size_t hi, Best& best) const;

  std::vector<Coords> points_;      // in tree order: the median of each range is its node
  std::vector<std::uint8_t> axis_;  // split axis of the node at each median index
};

/// rho(p)^2 of every input point, by index: the squared distance to its k-th nearest other
/// distinct point (copies of a point share it, as they share one vertex). Needs the points
/// alone, so the in-core reconstruction computes it while the triangulation is built.
std::vector<double> squared_rho_of_points(const std::vector<Vec3>& points, int k);

}  // namespace convect::core
