#include "sample_window.hpp"

#include <algorithm>

#include "convect/core/surface_smoothing.hpp"

namespace convect::streaming {

double SampleWindow::coordinate(const core::Vec3& p) const {
  return axis_ == Axis::x ? p.x : axis_ == Axis::y ? p.y : p.z;
}

void SampleWindow::add(const std::vector<core::Vec3>& points, double next_lower_bound) {
  bound_ = next_lower_bound;
  if (points.empty()) return;
  double top = coordinate(points.front());
  for (const core::Vec3& p : points) top = std::max(top, coordinate(p));
  slices_.push_back({top, points});
  held_ += points.size();
  tree_.reset();
}

void SampleWindow::finish() { bound_ = std::numeric_limits<double>::infinity(); }

std::optional<core::Vec3> SampleWindow::target(const core::Vec3& v) {
  if (!(coordinate(v) + radius_ < bound_)) return std::nullopt;
  if (!tree_) {
    std::vector<core::KNearest::Coords> all;
    all.reserve(held_);
    for (const Slice& s : slices_)
      for (const core::Vec3& p : s.points) all.push_back({p.x, p.y, p.z});
    tree_ = std::make_unique<core::KNearest>(std::move(all));
  }
  return core::plane_fit_projection(v, core::nearest_within(*tree_, v, k_, radius_));
}

void SampleWindow::forget_below(double floor) {
  while (!slices_.empty() && slices_.front().top < floor - radius_) {
    held_ -= slices_.front().points.size();
    slices_.pop_front();
    tree_.reset();
  }
}

}  // namespace convect::streaming
