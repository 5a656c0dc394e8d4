#include "future_region.hpp"

#include <CGAL/Interval_nt.h>
#include <CGAL/Simple_cartesian.h>

#include <algorithm>
#include <cmath>
#include <limits>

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

double FutureRegion::final_threshold(const core::Delaunay& dt, core::Cell_handle c) const {
  constexpr double kNever = std::numeric_limits<double>::infinity();
  const int a = axis_;
  if (dt.is_infinite(c)) {
    // F lies inside the hull facet's plane when max over F of n.x < n.p, n the outward normal.
    const int inf = c->index(dt.infinite_vertex());
    const core::Point& p = c->vertex((inf + 1) & 3)->point();
    const core::Vector n0 = CGAL::cross_product(c->vertex((inf + 2) & 3)->point() - p, c->vertex((inf + 3) & 3)->point() - p);
    core::Cell_handle inside = c->neighbor(inf);
    const bool flip = n0 * (inside->vertex(inside->index(c))->point() - p) > 0;
    const core::Vector n = flip ? -n0 : n0;
    double rest = 0;  // max of n.x over the axes other than a
    for (int k = 0; k < 3; ++k)
      if (k != a) rest += n[k] * (n[k] > 0 ? coord(bounds_.max, k) : coord(bounds_.min, k));
    const double np = n * (p - CGAL::ORIGIN);
    if (n[a] >= 0) return rest + n[a] * coord(bounds_.max, a) < np ? -kNever : kNever;
    return (np - rest) / n[a] - 1e-9 * (std::fabs((np - rest) / n[a]) + 1);
  }
  const core::Point& p0 = c->vertex(0)->point();
  const core::Point center = CGAL::circumcenter(p0, c->vertex(1)->point(), c->vertex(2)->point(), c->vertex(3)->point());
  const double r2 = CGAL::squared_distance(center, p0);
  double d2 = 0;  // squared distance from the center to the box, across the other axes
  for (int k = 0; k < 3; ++k) {
    if (k == a) continue;
    const double g = std::max({0.0, coord(bounds_.min, k) - center[k], center[k] - coord(bounds_.max, k)});
    d2 += g * g;
  }
  if (d2 >= r2) return -kNever;
  const double top = center[a] + std::sqrt(r2 - d2);
  return std::min(top, coord(bounds_.max, a)) - 1e-9 * (std::fabs(top) + std::sqrt(r2) + 1);
}

bool FutureRegion::farther_than(const core::Point& center, double r2) const {
  if (empty()) return true;
  CGAL::Protect_FPU_rounding<true> protect;
  // A double squared distance can be below the true one by a few ulps: keep a margin.
  return squared_distance_lower_bound(to_interval(center), box()) * (1 - 1e-12) > r2;
}

}  // namespace convect::streaming
