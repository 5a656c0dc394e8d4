#include "convect/core/delaunay_noise.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <tuple>
#include <vector>

#include "convect/core/affine_span.hpp"
#include "convect/core/delaunay_insertion.hpp"
#include "convect/core/delaunay_k_nearest.hpp"
#include "convect/core/local_density.hpp"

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

/// A unit vector spanning the kernel of the symmetric matrix [a b c; b d e; c e f] - lambda I:
/// the largest cross product of two of its rows.
Vec3 eigenvector(double a, double b, double c, double d, double e, double f, double lambda) {
  const Vec3 r0{a - lambda, b, c}, r1{b, d - lambda, e}, r2{c, e, f - lambda};
  auto cross = [](const Vec3& u, const Vec3& v) {
    return Vec3{u.y * v.z - u.z * v.y, u.z * v.x - u.x * v.z, u.x * v.y - u.y * v.x};
  };
  Vec3 best = cross(r0, r1);
  for (const Vec3& c2 : {cross(r0, r2), cross(r1, r2)})
    if (norm(c2) > norm(best)) best = c2;
  const double n = norm(best);
  return n > 0 ? Vec3{best.x / n, best.y / n, best.z / n} : Vec3{0, 0, 1};
}

/// The root mean square residual of the least-squares quadric height h = a x^2 + b x y + c y^2
/// + d x + e y + f over `local` (x, y along the plane, h across it), over its degrees of freedom.
double quadric_deviation(const std::vector<Vec3>& local) {
  constexpr int kTerms = 6;
  double m[kTerms][kTerms + 1] = {};
  for (const Vec3& p : local) {
    const double t[kTerms] = {p.x * p.x, p.x * p.y, p.y * p.y, p.x, p.y, 1};
    for (int i = 0; i < kTerms; ++i) {
      for (int j = 0; j < kTerms; ++j) m[i][j] += t[i] * t[j];
      m[i][kTerms] += t[i] * p.z;
    }
  }
  for (int col = 0; col < kTerms; ++col) {  // Gaussian elimination, partial pivoting
    int pivot = col;
    for (int r = col + 1; r < kTerms; ++r)
      if (std::abs(m[r][col]) > std::abs(m[pivot][col])) pivot = r;
    if (std::abs(m[pivot][col]) < 1e-300) return -1;
    std::swap(m[col], m[pivot]);
    for (int r = 0; r < kTerms; ++r) {
      if (r == col) continue;
      const double factor = m[r][col] / m[col][col];
      for (int j = col; j <= kTerms; ++j) m[r][j] -= factor * m[col][j];
    }
  }
  double squares = 0;
  for (const Vec3& p : local) {
    const double t[kTerms] = {p.x * p.x, p.x * p.y, p.y * p.y, p.x, p.y, 1};
    double h = 0;
    for (int i = 0; i < kTerms; ++i) h += t[i] * m[i][kTerms] / m[i][i];
    squares += (p.z - h) * (p.z - h);
  }
  return std::sqrt(squares / static_cast<double>(local.size() - kTerms));
}

double median(std::vector<double>& v) {
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

/// One sample's figures: its neighbourhood `around` (the sample first, then its k nearest other
/// samples, nearest first), the k-th of them `squared_radius` away. Appends the deviation of the
/// quadric over their plane and the spacing of k points spread over the disc they cover; nothing
/// where the quadric is degenerate.
void add_sample(const std::vector<Vec3>& around, double squared_radius, int k, std::vector<double>& deviations,
                std::vector<double>& spacings) {
  double cx = 0, cy = 0, cz = 0;
  for (const Vec3& p : around) cx += p.x, cy += p.y, cz += p.z;
  const double m = static_cast<double>(around.size());
  cx /= m, cy /= m, cz /= m;
  double xx = 0, xy = 0, xz = 0, yy = 0, yz = 0, zz = 0;
  for (const Vec3& p : around) {
    const double x = p.x - cx, y = p.y - cy, z = p.z - cz;
    xx += x * x, xy += x * y, xz += x * z, yy += y * y, yz += y * z, zz += z * z;
  }
  // The neighbours in the frame of their least-squares plane, the quadric's residual.
  const Vec3 normal = eigenvector(xx, xy, xz, yy, yz, zz, least_eigenvalue(xx, xy, xz, yy, yz, zz));
  const Vec3 seed = std::abs(normal.x) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
  const double along = dot(normal, seed);
  Vec3 u = sub(seed, Vec3{normal.x * along, normal.y * along, normal.z * along});
  const double un = norm(u);
  u = {u.x / un, u.y / un, u.z / un};
  const Vec3 w{normal.y * u.z - normal.z * u.y, normal.z * u.x - normal.x * u.z, normal.x * u.y - normal.y * u.x};
  std::vector<Vec3> local;
  for (const Vec3& p : around) {
    const Vec3 d{p.x - cx, p.y - cy, p.z - cz};
    local.push_back({dot(d, u), dot(d, w), dot(d, normal)});
  }
  const double deviation = quadric_deviation(local);
  if (deviation < 0) return;
  deviations.push_back(deviation);
  spacings.push_back(std::sqrt(M_PI * squared_radius / k));
}

NoiseEstimate medians(std::vector<double>& deviations, std::vector<double>& spacings) {
  NoiseEstimate out;
  if (deviations.empty()) return out;
  out.samples = deviations.size();
  out.deviation = median(deviations);
  out.spacing = median(spacings);
  return out;
}

Vec3 vec(const Point& p) { return {p.x(), p.y(), p.z()}; }

}  // namespace

NoiseEstimate estimate_noise(const Delaunay& dt, std::size_t samples, int k) {
  const std::size_t n = dt.number_of_vertices();
  if (n < static_cast<std::size_t>(k) + 1 || samples == 0) return {};
  const std::size_t step = std::max<std::size_t>(1, n / samples);
  DelaunayKNearest nearest(dt);
  std::vector<double> deviations, spacings;
  std::size_t index = 0;
  for (auto v = dt.finite_vertices_begin(); v != dt.finite_vertices_end(); ++v, ++index) {
    if (index % step != 0 || deviations.size() == samples || v->info().scaffold) continue;
    int found = 0;
    const double squared_radius = nearest.kth_other_squared_distance(v, k, found);
    if (found < k) continue;
    std::vector<Vec3> around{vec(v->point())};
    for (Vertex_handle u : nearest.nearest()) around.push_back(vec(u->point()));
    add_sample(around, squared_radius, k, deviations, spacings);
  }
  return medians(deviations, spacings);
}

NoiseEstimate estimate_noise(const std::vector<Vec3>& points) {
  // What estimate_noise(dt) finds on the points' triangulation, without building it (the 20,000
  // first points along the axis that decide the automatic spacing: 0.10 -> 0.013 s): its vertices
  // are the distinct points in insert_points' spatial order, and their nearest neighbours those
  // of a k-d tree (the Delaunay graph's walk is exact).
  constexpr std::size_t samples = kNoiseSamples;
  constexpr int k = kNoiseNeighbours;
  AffineSpan span;
  if (std::none_of(points.begin(), points.end(), [&](const Vec3& p) { return span.add(Point(p.x, p.y, p.z)); })) return {};
  // Each point's first copy in spatial order stands for its copies, as the triangulation merges them.
  const std::vector<std::uint32_t> order = spatial_order(points);
  std::vector<std::uint32_t> rank(points.size());
  for (std::uint32_t r = 0; r < order.size(); ++r) rank[order[r]] = r;
  std::vector<std::uint32_t> by_coords(points.size());
  std::iota(by_coords.begin(), by_coords.end(), 0u);
  auto coords = [&](std::uint32_t i) { return std::tie(points[i].x, points[i].y, points[i].z); };
  std::sort(by_coords.begin(), by_coords.end(), [&](std::uint32_t a, std::uint32_t b) {
    return coords(a) != coords(b) ? coords(a) < coords(b) : rank[a] < rank[b];
  });
  std::vector<bool> copy(points.size(), false);
  std::vector<KNearest::Coords> distinct;
  for (std::size_t j = 0; j < by_coords.size(); ++j) {
    const std::uint32_t i = by_coords[j];
    copy[i] = j > 0 && coords(i) == coords(by_coords[j - 1]);
    if (!copy[i]) distinct.push_back({points[i].x, points[i].y, points[i].z});
  }
  const std::size_t n = distinct.size();
  if (n < static_cast<std::size_t>(k) + 1) return {};
  const KNearest tree(std::move(distinct));
  const std::size_t step = std::max<std::size_t>(1, n / samples);
  std::vector<double> deviations, spacings;
  std::size_t index = 0;
  for (std::uint32_t i : order) {
    if (copy[i]) continue;
    if (index++ % step != 0 || deviations.size() == samples) continue;
    const std::vector<KNearest::Coords> found = tree.nearest({points[i].x, points[i].y, points[i].z}, k + 1);
    std::vector<Vec3> around;
    for (const KNearest::Coords& c : found) around.push_back({c[0], c[1], c[2]});
    add_sample(around, squared_distance(found.front(), found.back()), k, deviations, spacings);
  }
  return medians(deviations, spacings);
}

}  // namespace convect::core
