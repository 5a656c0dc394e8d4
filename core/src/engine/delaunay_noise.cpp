#include "convect/core/delaunay_noise.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "convect/core/delaunay_k_nearest.hpp"

namespace convect::core {
namespace {

/// The least eigenvalue of the symmetric 3x3 matrix [a b c; b d e; c e f] (the trigonometric
/// solution of its characteristic cubic).
double least_eigenvalue(double a, double b, double c, double d, double e, double f) {
  const double off = b * b + c * c + e * e;
  const double q = (a + d + f) / 3;
  const double p2 = (a - q) * (a - q) + (d - q) * (d - q) + (f - q) * (f - q) + 2 * off;
  if (p2 <= 0) return q;
  const double p = std::sqrt(p2 / 6);
  // B = (A - qI) / p; r = det(B) / 2, clamped to [-1, 1].
  const double ba = (a - q) / p, bd = (d - q) / p, bf = (f - q) / p, bb = b / p, bc = c / p, be = e / p;
  const double det = ba * (bd * bf - be * be) - bb * (bb * bf - be * bc) + bc * (bb * be - bd * bc);
  const double r = std::clamp(det / 2, -1.0, 1.0);
  const double phi = std::acos(r) / 3;
  return q + 2 * p * std::cos(phi + 2 * M_PI / 3);
}

double median(std::vector<double>& v) {
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

}  // namespace

NoiseEstimate estimate_noise(const Delaunay& dt, std::size_t samples, int k) {
  NoiseEstimate out;
  const std::size_t n = dt.number_of_vertices();
  if (n < static_cast<std::size_t>(k) + 1 || samples == 0) return out;
  const std::size_t step = std::max<std::size_t>(1, n / samples);
  DelaunayKNearest nearest(dt);
  std::vector<double> deviations, spacings;
  std::size_t index = 0;
  for (auto v = dt.finite_vertices_begin(); v != dt.finite_vertices_end(); ++v, ++index) {
    if (index % step != 0 || deviations.size() == samples || v->info().scaffold) continue;
    int found = 0;
    const double squared_radius = nearest.kth_other_squared_distance(v, k, found);
    if (found < k) continue;
    std::vector<Point> around{v->point()};
    for (Vertex_handle u : nearest.nearest()) around.push_back(u->point());
    double cx = 0, cy = 0, cz = 0;
    for (const Point& p : around) cx += p.x(), cy += p.y(), cz += p.z();
    const double m = static_cast<double>(around.size());
    cx /= m, cy /= m, cz /= m;
    double xx = 0, xy = 0, xz = 0, yy = 0, yz = 0, zz = 0;
    for (const Point& p : around) {
      const double x = p.x() - cx, y = p.y() - cy, z = p.z() - cz;
      xx += x * x, xy += x * y, xz += x * z, yy += y * y, yz += y * z, zz += z * z;
    }
    deviations.push_back(std::sqrt(std::max(0.0, least_eigenvalue(xx, xy, xz, yy, yz, zz) / m)));
    spacings.push_back(std::sqrt(M_PI * squared_radius / k));
  }
  if (deviations.empty()) return out;
  out.samples = deviations.size();
  out.deviation = median(deviations);
  out.spacing = median(spacings);
  return out;
}

}  // namespace convect::core
