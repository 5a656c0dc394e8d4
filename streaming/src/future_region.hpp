#pragma once
// Certification against later points (paper 001 section 3.2): the region F = B ∩ {axis >= bound}
// is where every later point must fall, so a ball that F cannot reach is final. All tests are
// certified (interval arithmetic or exact predicates): when in doubt they answer "not final",
// which only delays a decision.
#include "convect/core/convection.hpp"
#include "convect/core/delaunay.hpp"
#include "convect/streaming/stream_types.hpp"

namespace convect::streaming {

class FutureRegion final : public core::LaterPoints {
 public:
  FutureRegion(const Box& bounds, Axis axis) : bounds_(bounds), axis_(static_cast<int>(axis)) {}

  /// Later points have a sweep coordinate of at least `bound`.
  void raise(double bound) { bound_ = bound; }
  /// No later point at all.
  void close() { closed_ = true; }
  bool empty() const;

  /// True when no point of F lies inside or on the circumsphere of finite cell `c`, or, for an
  /// infinite cell, on or beyond the plane of its hull facet: no later point can destroy `c`.
  bool cell_is_final(const core::Delaunay& dt, core::Cell_handle c) const;

  /// An estimate (double arithmetic, a little low) of the bound above which `c` becomes final;
  /// -infinity when it is final whatever the bound, +infinity when only close() makes it final.
  /// Only schedules cell_is_final, which certifies.
  double final_threshold(const core::Delaunay& dt, core::Cell_handle c) const;

  /// True when every point of F is at squared distance > r2 from `center` with room for the
  /// rounding of a double squared distance, so that no later point can come within r2.
  bool farther_than(const core::Point& center, double r2) const;
  bool cannot_enter(const core::Point& center, double squared_radius) const override {
    return farther_than(center, squared_radius);
  }

 private:
  /// F as a box (meaningful when not empty).
  Box box() const;

  Box bounds_;
  int axis_;
  double bound_ = -std::numeric_limits<double>::infinity();
  bool closed_ = false;
};

}  // namespace convect::streaming
