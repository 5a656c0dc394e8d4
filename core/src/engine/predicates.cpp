#include "convect/core/predicates.hpp"

#include <cmath>

namespace convect::core {

bool in_diametral_sphere(const Point& a, const Point& b, const Point& c, const Point& d) {
  // With a at the origin, the circumcenter of (0, b, c) is o = (w x n) / (2 |n|^2), where
  // n = b x c and w = |b|^2 c - |c|^2 b. Then |d - o|^2 < |o|^2  <=>  E = d.(w x n) - |d|^2 |n|^2 > 0.
  // A second evaluation with absolute values bounds the rounding error: each term of E carries at
  // most 12 roundings (the translation included), so |fl(E) - E| <= 12 u * fl(Eabs) * (1 + tiny).
  const double bx = b.x() - a.x(), by = b.y() - a.y(), bz = b.z() - a.z();
  const double cx = c.x() - a.x(), cy = c.y() - a.y(), cz = c.z() - a.z();
  const double dx = d.x() - a.x(), dy = d.y() - a.y(), dz = d.z() - a.z();
  const double nx = by * cz - bz * cy, ny = bz * cx - bx * cz, nz = bx * cy - by * cx;
  const double nax = std::fabs(by * cz) + std::fabs(bz * cy), nay = std::fabs(bz * cx) + std::fabs(bx * cz),
               naz = std::fabs(bx * cy) + std::fabs(by * cx);
  const double b2 = bx * bx + by * by + bz * bz, c2 = cx * cx + cy * cy + cz * cz;
  const double wx = b2 * cx - c2 * bx, wy = b2 * cy - c2 * by, wz = b2 * cz - c2 * bz;
  const double wax = b2 * std::fabs(cx) + c2 * std::fabs(bx), way = b2 * std::fabs(cy) + c2 * std::fabs(by),
               waz = b2 * std::fabs(cz) + c2 * std::fabs(bz);
  const double mx = wy * nz - wz * ny, my = wz * nx - wx * nz, mz = wx * ny - wy * nx;
  const double max_ = way * naz + waz * nay, may = waz * nax + wax * naz, maz = wax * nay + way * nax;
  const double d2 = dx * dx + dy * dy + dz * dz;
  const double n2 = nx * nx + ny * ny + nz * nz, na2 = nax * nax + nay * nay + naz * naz;
  const double e = dx * mx + dy * my + dz * mz - d2 * n2;
  const double e_abs = std::fabs(dx) * max_ + std::fabs(dy) * may + std::fabs(dz) * maz + d2 * na2;
  // 1e-14 > 12 * 2^-53 with a wide margin; the range guard keeps the bound free of underflow
  // and overflow.
  if (e_abs > 1e-250 && e_abs < 1e250 && std::fabs(e) > 1e-14 * e_abs) return e > 0;
  return CGAL::side_of_bounded_sphere(a, b, c, d) == CGAL::ON_BOUNDED_SIDE;
}

}  // namespace convect::core
