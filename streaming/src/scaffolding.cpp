#include "scaffolding.hpp"

#include <algorithm>
#include <cmath>

namespace convect::streaming {
namespace {

bool inside(const core::Point& p, const Box& b) { return streaming::inside(core::Vec3{p.x(), p.y(), p.z()}, b); }

/// The circumcenter of finite cell t, nullopt when t is flat.
std::optional<core::Point> circumcenter(core::Cell_handle t) {
  const core::Point& p0 = t->vertex(0)->point();
  const core::Point& p1 = t->vertex(1)->point();
  const core::Point& p2 = t->vertex(2)->point();
  const core::Point& p3 = t->vertex(3)->point();
  if (CGAL::coplanar(p0, p1, p2, p3)) return std::nullopt;
  return CGAL::circumcenter(p0, p1, p2, p3);
}

}  // namespace

Box scaffolding_box(const Box& bounds) {
  const core::Vec3 extent = core::sub(bounds.max, bounds.min);
  const double margin = std::max(0.01 * core::norm(extent), 1e-6);
  const core::Vec3 grow{margin, margin, margin};
  return {core::sub(bounds.min, grow), core::add(bounds.max, grow)};
}

std::array<core::Point, 8> box_corners(const Box& box) {
  std::array<core::Point, 8> out;
  for (int k = 0; k < 8; ++k)
    out[k] = core::Point(k & 1 ? box.max.x : box.min.x, k & 2 ? box.max.y : box.min.y, k & 4 ? box.max.z : box.min.z);
  return out;
}

std::optional<core::Point> refinement_point(core::Cell_handle t, const Box& box) {
  const std::optional<core::Point> center = circumcenter(t);
  if (!center) return std::nullopt;
  const core::Point& ct = *center;
  if (inside(ct, box)) return ct;
  // A facet that ct sees: ct and the opposite vertex on different sides of its plane (one exists,
  // since ct lies outside the box and so outside t). Of several, the one whose plane is farthest
  // from ct: a choice made by the geometry, not by the order of the cell's vertices, so that the
  // result does not depend on how the triangulation was built.
  int f = 0;
  double farthest = -1;
  for (int i = 0; i < 4; ++i) {
    const core::Point &a = t->vertex((i + 1) & 3)->point(), &b = t->vertex((i + 2) & 3)->point(),
                      &c = t->vertex((i + 3) & 3)->point();
    if (CGAL::orientation(a, b, c, ct) != -CGAL::orientation(a, b, c, t->vertex(i)->point())) continue;
    const double d = CGAL::squared_distance(ct, core::Kernel::Plane_3(a, b, c));
    if (d > farthest) farthest = d, f = i;
  }
  const std::array<core::Point, 3> q{t->vertex((f + 1) & 3)->point(), t->vertex((f + 2) & 3)->point(),
                                     t->vertex((f + 3) & 3)->point()};
  const core::Point cf = CGAL::circumcenter(q[0], q[1], q[2]);
  if (inside(cf, box)) return cf;
  // The edge of the facet that cf sees, within the facet's plane: cf and the opposite vertex on
  // different sides of the edge's line (cf lies outside the box, hence outside the facet); of
  // two, the one whose line is farthest from cf.
  const core::Vector normal = CGAL::cross_product(q[1] - q[0], q[2] - q[0]);
  int e = 0;
  farthest = -1;
  for (int k = 0; k < 3; ++k) {
    const core::Point &a = q[(k + 1) % 3], &b = q[(k + 2) % 3];
    if (CGAL::cross_product(b - a, cf - a) * normal >= 0) continue;
    const double d = CGAL::squared_distance(cf, core::Kernel::Line_3(a, b));
    if (d > farthest) farthest = d, e = k;
  }
  return CGAL::midpoint(q[(e + 1) % 3], q[(e + 2) % 3]);
}

std::optional<core::Point> inner_refinement_point(core::Cell_handle t, int entered, const Box& box) {
  const std::optional<core::Point> center = circumcenter(t);
  if (!center) return std::nullopt;
  const core::Point& ct = *center;
  const double radius = std::sqrt(CGAL::squared_distance(ct, t->vertex(0)->point()));
  const core::Point& a = t->vertex((entered + 1) & 3)->point();
  core::Vector n = CGAL::cross_product(t->vertex((entered + 2) & 3)->point() - a,
                                       t->vertex((entered + 3) & 3)->point() - a);
  n = n / std::sqrt(n.squared_length());
  if (n * (t->vertex(entered)->point() - a) < 0) n = -n;  // toward t's side
  const double from_plane = n * (ct - a);                 // signed, positive on t's side
  const core::Point q = ct + ((radius - from_plane) / 2) * n;
  if (!inside(q, box)) return std::nullopt;
  return q;
}

std::optional<core::Point> pole_refinement_point(core::Cell_handle t, double below, Axis axis, const Box& box) {
  const std::optional<core::Point> center = circumcenter(t);
  if (!center) return std::nullopt;
  const core::Point& ct = *center;
  const double radius = std::sqrt(CGAL::squared_distance(ct, t->vertex(0)->point()));
  const double c = coordinate(ct, axis);
  if (c >= below) return std::nullopt;
  const double to = std::min(c + 0.9 * radius, below);  // not c + min(...): that may round past `below`
  const core::Point q(axis == Axis::x ? to : ct.x(), axis == Axis::y ? to : ct.y(), axis == Axis::z ? to : ct.z());
  if (!inside(q, box)) return std::nullopt;
  return q;
}

}  // namespace convect::streaming
