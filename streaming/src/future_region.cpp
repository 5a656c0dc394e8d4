#include "future_region.hpp"

#include <CGAL/Interval_nt.h>
#include <CGAL/Simple_cartesian.h>

#include <algorithm>

namespace convect::streaming {
namespace {

// Unprotected intervals: every function using them sets the rounding mode once.
using Interval = CGAL::Interval_nt<false>;
using IntervalKernel = CGAL::Simple_cartesian<Interval>;
using IPoint = IntervalKernel::Point_3;

IPoint to_interval(const core::Point& p) { return IPoint(p.x(), p.y(), p.z()); }

double coord(const core::Vec3& v, int k) { return k == 0 ? v.x : k == 1 ? v.y : v.z; }

/// A certified lower bound of the squared distance from `center` to box `b`.
double squared_distance_lower_bound(const IPoint& center, const Box& b) {
  Interval sum(0);
  for (int k = 0; k < 3; ++k) {
    const Interval c = center[k];
    const double gap =
        std::max({0.0, (Interval(coord(b.min, k)) - c).inf(), (c - Interval(coord(b.max, k))).inf()});
    sum += Interval(gap) * Interval(gap);
  }
  return sum.inf();
}

}  // namespace

bool FutureRegion::empty() const { return closed_ || bound_ > coord(bounds_.max, axis_); }

Box FutureRegion::box() const {
  Box f = bounds_;
  double& lo = axis_ == 0 ? f.min.x : axis_ == 1 ? f.min.y : f.min.z;
  lo = std::max(lo, bound_);
  return f;
}

bool FutureRegion::cell_is_final(const core::Delaunay& dt, core::Cell_handle c) const {
  if (empty()) return true;
  const Box f = box();
  if (dt.is_infinite(c)) {
    // Final when all of F lies strictly on the inner side of the hull facet's plane.
    const int inf = c->index(dt.infinite_vertex());
    const core::Point& a = c->vertex((inf + 1) & 3)->point();
    const core::Point& b = c->vertex((inf + 2) & 3)->point();
    const core::Point& d = c->vertex((inf + 3) & 3)->point();
    core::Cell_handle inside = c->neighbor(inf);
    const core::Point& apex = inside->vertex(inside->index(c))->point();
    const CGAL::Orientation inner = CGAL::orientation(a, b, d, apex);
    for (int corner = 0; corner < 8; ++corner) {
      const core::Point q(corner & 1 ? f.max.x : f.min.x, corner & 2 ? f.max.y : f.min.y,
                          corner & 4 ? f.max.z : f.min.z);
      if (CGAL::orientation(a, b, d, q) != inner) return false;
    }
    return true;
  }
  // A double evaluation first: most cells tested are plainly not final yet.
  {
    const core::Point& p0 = c->vertex(0)->point();
    const core::Point center = CGAL::circumcenter(p0, c->vertex(1)->point(), c->vertex(2)->point(), c->vertex(3)->point());
    double gap2 = 0;
    for (int k = 0; k < 3; ++k) {
      const double g = std::max({0.0, coord(f.min, k) - center[k], center[k] - coord(f.max, k)});
      gap2 += g * g;
    }
    if (!(gap2 > CGAL::squared_distance(center, p0) * (1 + 1e-9))) return false;
  }
  CGAL::Protect_FPU_rounding<true> protect;
  const IPoint p0 = to_interval(c->vertex(0)->point());
  const IPoint center = CGAL::circumcenter(p0, to_interval(c->vertex(1)->point()), to_interval(c->vertex(2)->point()),
                                           to_interval(c->vertex(3)->point()));
  const double r2_upper = CGAL::squared_distance(center, p0).sup();
  return squared_distance_lower_bound(center, f) > r2_upper;
}

bool FutureRegion::farther_than(const core::Point& center, double r2) const {
  if (empty()) return true;
  CGAL::Protect_FPU_rounding<true> protect;
  // A double squared distance can be below the true one by a few ulps: keep a margin.
  return squared_distance_lower_bound(to_interval(center), box()) * (1 - 1e-12) > r2;
}

}  // namespace convect::streaming
