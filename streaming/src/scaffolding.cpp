#include "scaffolding.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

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

double face_margin(const Box& bounds) { return 0.5 * (bounds.min.x - scaffolding_box(bounds).min.x); }

std::vector<core::Point> face_points(const Box& bounds, Axis axis, double from, double to, double spacing) {
  const double margin = face_margin(bounds);
  const core::Vec3 lo = core::sub(bounds.min, {margin, margin, margin}), hi = core::add(bounds.max, {margin, margin, margin});
  const int a = static_cast<int>(axis), u = (a + 1) % 3, w = (a + 2) % 3;
  auto get = [](const core::Vec3& p, int k) { return coordinate(p, static_cast<Axis>(k)); };
  auto steps = [&](int k) { return std::max(1, static_cast<int>(std::ceil((get(hi, k) - get(lo, k)) / spacing))); };
  // A number in [-0.25, 0.25) from the grid place (a splitmix64 step).
  auto jitter = [](std::uint64_t key) {
    key += 0x9e3779b97f4a7c15ull;
    key = (key ^ (key >> 30)) * 0xbf58476d1ce4e5b9ull;
    key = (key ^ (key >> 27)) * 0x94d049bb133111ebull;
    key ^= key >> 31;
    return static_cast<double>(key >> 11) / 9007199254740992.0 * 0.5 - 0.25;
  };
  // The point at grid place (i, j) of a face spanning coordinates k and l, the third fixed.
  std::vector<core::Point> out;
  auto add = [&](int face, int k, int l, int i, int j, int fixed, double at) {
    const std::uint64_t key = (static_cast<std::uint64_t>(face) << 56) ^ (static_cast<std::uint64_t>(i) << 28) ^
                              static_cast<std::uint64_t>(j);
    const double sk = (get(hi, k) - get(lo, k)) / steps(k), sl = (get(hi, l) - get(lo, l)) / steps(l);
    double c[3];
    c[k] = get(lo, k) + (i + 0.5 + jitter(key)) * sk;
    c[l] = get(lo, l) + (j + 0.5 + jitter(~key)) * sl;
    c[fixed] = at;
    if (c[a] > from && c[a] <= to) out.emplace_back(c[0], c[1], c[2]);
  };
  // The four faces along the axis, at the grid places whose axis coordinate may fall in (from, to].
  const double sa = (get(hi, a) - get(lo, a)) / steps(a);
  from = std::max(from, get(lo, a) - sa);  // the first slice's is minus infinity
  to = std::min(to, get(hi, a) + sa);
  const int first = std::max(0, static_cast<int>(std::floor((from - get(lo, a)) / sa)) - 1);
  const int last = std::min(steps(a) - 1, static_cast<int>(std::ceil((to - get(lo, a)) / sa)) + 1);
  for (int side = 0; side < 2; ++side)
    for (int across : {u, w}) {
      const int along = across == u ? w : u;
      const int face = 2 * across + side;
      for (int i = first; i <= last; ++i)
        for (int j = 0; j < steps(along); ++j) add(face, a, along, i, j, across, get(side ? hi : lo, across));
    }
  // The two faces across the axis, once the interval reaches their plane.
  for (int side = 0; side < 2; ++side) {
    const double at = get(side ? hi : lo, a);
    if (!(at > from && at <= to)) continue;
    for (int i = 0; i < steps(u); ++i)
      for (int j = 0; j < steps(w); ++j) add(6 + side, u, w, i, j, a, at);
  }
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
