#pragma once
// The samples a streamed smoothing needs (core/surface_smoothing.hpp): the plane of a vertex
// takes its k nearest samples within a radius, so its target is certain once the bound lies more
// than that radius above it, and a sample can go once no vertex still to be placed lies within
// the radius of it.
#include <deque>
#include <memory>
#include <optional>
#include <limits>
#include <vector>

#include "convect/core/local_density.hpp"
#include "convect/streaming/stream_types.hpp"

namespace convect::streaming {

class SampleWindow {
 public:
  SampleWindow(Axis axis, int k, double radius) : axis_(axis), k_(k), radius_(radius) {}

  /// A slice's samples (distinct points, distinct from those before); no later sample lies
  /// below `next_lower_bound`.
  void add(const std::vector<core::Vec3>& points, double next_lower_bound);
  /// No later sample.
  void finish();
  /// The smoothing target of a vertex at `v` (core::plane_fit_projection of
  /// core::nearest_within), once every sample within the radius has arrived; nullopt before.
  std::optional<core::Vec3> target(const core::Vec3& v);
  /// Forgets the samples that no vertex at or above `floor` along the axis can reach.
  void forget_below(double floor);

  std::size_t size() const { return held_; }

 private:
  Axis axis_;
  int k_;
  double radius_;
  double bound_ = -std::numeric_limits<double>::infinity();
  /// A slice's samples in a tree of their own: a vertex's samples lie in the few slices whose
  /// range along the axis comes within the radius of it.
  struct Slice {
    double bottom, top;  // the least and largest coordinate along the axis
    std::size_t size;
    std::unique_ptr<core::KNearest> tree;
  };
  std::deque<Slice> slices_;
  std::size_t held_ = 0;
};

}  // namespace convect::streaming
