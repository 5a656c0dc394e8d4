#include "sample_window.hpp"

#include <algorithm>

#include "convect/core/surface_smoothing.hpp"

namespace convect::streaming {

void SampleWindow::add(const std::vector<core::Vec3>& points, double next_lower_bound) {
  bound_ = next_lower_bound;
  if (points.empty()) return;
  Slice slice{coordinate(points.front(), axis_), coordinate(points.front(), axis_), points.size(), nullptr};
  std::vector<core::KNearest::Coords> coords;
  coords.reserve(points.size());
  for (const core::Vec3& p : points) {
    slice.bottom = std::min(slice.bottom, coordinate(p, axis_));
    slice.top = std::max(slice.top, coordinate(p, axis_));
    coords.push_back({p.x, p.y, p.z});
  }
  slice.tree = std::make_unique<core::KNearest>(std::move(coords));
  held_ += points.size();
  slices_.push_back(std::move(slice));
}

void SampleWindow::finish() { bound_ = std::numeric_limits<double>::infinity(); }

std::optional<core::Vec3> SampleWindow::target(const core::Vec3& v) {
  const double c = coordinate(v, axis_);
  if (!(c + radius_ < bound_)) return std::nullopt;
  std::vector<const core::KNearest*> near;  // the slices within reach
  for (const Slice& s : slices_)
    if (s.top >= c - radius_ && s.bottom <= c + radius_) near.push_back(s.tree.get());
  return core::plane_fit_projection(v, core::nearest_within(near, v, k_, radius_));
}

void SampleWindow::forget_below(double floor) {
  while (!slices_.empty() && slices_.front().top < floor - radius_) {
    held_ -= slices_.front().size;
    slices_.pop_front();
  }
}

}  // namespace convect::streaming
