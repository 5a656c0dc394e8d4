#pragma once
// Simplification while streaming (paper 001, introduction): a point closer than a given spacing
// to a point already kept is dropped.
#include <array>
#include <cstdint>
#include <deque>
#include <unordered_map>
#include <vector>

#include "convect/streaming/stream_types.hpp"

namespace convect::streaming {

/// Points must come in non-decreasing order along the axis. A kept point more than `spacing`
/// behind the latest one can no longer be close to a later point and is forgotten, so memory
/// follows the band of that width, not the stream.
class SpacingFilter {
 public:
  /// `spacing` > 0.
  SpacingFilter(double spacing, Axis axis);

  /// True when p is kept: no kept point lies closer than the spacing.
  bool keep(const core::Vec3& p);

  /// Kept points still remembered.
  std::size_t held() const { return order_.size(); }

 private:
  using Key = std::array<std::int64_t, 3>;
  struct KeyHash {
    std::size_t operator()(const Key& k) const;
  };
  Key key(const core::Vec3& p) const;

  double spacing_;
  int axis_;
  /// Kept points by grid cell (cells of side `spacing`), oldest first in each cell.
  std::unordered_map<Key, std::vector<core::Vec3>, KeyHash> grid_;
  /// Kept points in arrival order (their sweep coordinate and cell), to forget them in order.
  std::deque<std::pair<double, Key>> order_;
};

}  // namespace convect::streaming
