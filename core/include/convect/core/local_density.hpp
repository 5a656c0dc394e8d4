#pragma once
// Local sampling density (paper 000 section 3.5): rho(v), the distance from a point to its k-th
// nearest other distinct input point.
#include <array>
#include <cstdint>
#include <vector>

namespace convect::core {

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

 private:
  void build(std::size_t lo, std::size_t hi);
  struct Best;
  void search(const Coords& q, std::size_t lo, std::size_t hi, Best& best) const;

  std::vector<Coords> points_;      // in tree order: the median of each range is its node
  std::vector<std::uint8_t> axis_;  // split axis of the node at each median index
};

}  // namespace convect::core
