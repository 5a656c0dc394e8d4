#include "spacing_filter.hpp"

#include <cmath>

namespace convect::streaming {
namespace {

double coord(const core::Vec3& p, int axis) { return axis == 0 ? p.x : axis == 1 ? p.y : p.z; }

}  // namespace

SpacingFilter::SpacingFilter(double spacing, Axis axis) : spacing_(spacing), axis_(static_cast<int>(axis)) {}

std::size_t SpacingFilter::KeyHash::operator()(const Key& k) const {
  return std::hash<std::int64_t>()(k[0] * 73856093 ^ k[1] * 19349663 ^ k[2] * 83492791);
}

SpacingFilter::Key SpacingFilter::key(const core::Vec3& p) const {
  return {static_cast<std::int64_t>(std::floor(p.x / spacing_)), static_cast<std::int64_t>(std::floor(p.y / spacing_)),
          static_cast<std::int64_t>(std::floor(p.z / spacing_))};
}

bool SpacingFilter::keep(const core::Vec3& p) {
  const double c = coord(p, axis_);
  while (!order_.empty() && order_.front().first < c - spacing_) {
    auto cell = grid_.find(order_.front().second);
    cell->second.erase(cell->second.begin());
    if (cell->second.empty()) grid_.erase(cell);
    order_.pop_front();
  }
  // A kept point closer than the spacing lies in one of the 27 cells around p's.
  const Key k = key(p);
  for (std::int64_t dx = -1; dx <= 1; ++dx)
    for (std::int64_t dy = -1; dy <= 1; ++dy)
      for (std::int64_t dz = -1; dz <= 1; ++dz) {
        auto cell = grid_.find({k[0] + dx, k[1] + dy, k[2] + dz});
        if (cell == grid_.end()) continue;
        for (const core::Vec3& q : cell->second) {
          const core::Vec3 d = core::sub(p, q);
          if (core::dot(d, d) < spacing_ * spacing_) return false;
        }
      }
  grid_[k].push_back(p);
  order_.emplace_back(c, k);
  return true;
}

}  // namespace convect::streaming
