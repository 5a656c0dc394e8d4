#include "surface_sampler.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

namespace convect::tools {
namespace {

using core::Vec3;
using Rng = std::mt19937_64;


Vec3 unit_sphere_point(Rng& rng) {
  std::normal_distribution<double> g;
  for (;;) {
    Vec3 p{g(rng), g(rng), g(rng)};
    const double n = norm(p);
    if (n > 1e-12) return scale(p, 1 / n);
  }
}

/// Area-weighted torus point: uniform angles, accepted with probability (R + r cos v) / (R + r).
Vec3 torus_point(Rng& rng, double R, double r) {
  std::uniform_real_distribution<double> angle(0, 2 * M_PI), u(0, 1);
  for (;;) {
    const double a = angle(rng), b = angle(rng);
    if (u(rng) * (R + r) > R + r * std::cos(b)) continue;
    return {(R + r * std::cos(b)) * std::cos(a), (R + r * std::cos(b)) * std::sin(a), r * std::sin(b)};
  }
}

/// Area-weighted point of the height field z = h(x, y): uniform (x, y), accepted with
/// probability sqrt(1 + |grad h|^2) / its maximum.
Vec3 terrain_point(Rng& rng) {
  std::uniform_real_distribution<double> u(-1, 1), accept(0, 1);
  const double max_stretch = std::sqrt(1 + 0.45 * 0.45 + 0.3 * 0.3);
  for (;;) {
    const double x = u(rng), y = u(rng);
    const double hx = 0.45 * std::cos(3 * x) * std::cos(2 * y), hy = -0.3 * std::sin(3 * x) * std::sin(2 * y);
    if (accept(rng) * max_stretch > std::sqrt(1 + hx * hx + hy * hy)) continue;
    return {x, y, 0.15 * std::sin(3 * x) * std::cos(2 * y)};
  }
}

Vec3 cube_point(Rng& rng) {
  std::uniform_real_distribution<double> u(-1, 1);
  std::uniform_int_distribution<int> face(0, 5);
  const int f = face(rng);
  const double s = (f % 2) ? 1.0 : -1.0, a = u(rng), b = u(rng);
  if (f < 2) return {s, a, b};
  if (f < 4) return {a, s, b};
  return {a, b, s};
}

/// Applies noise and rotation, both relative to the samples' own bounding box; returns the
/// rotation applied (the identity without `random_rotation`).
Rotation perturb(std::vector<Vec3>& points, const SampleOptions& o, Rng& rng) {
  Rotation r;
  if (points.empty()) return r;
  Vec3 lo = points[0], hi = points[0];
  for (const Vec3& p : points) {
    lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
    hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
  }
  if (o.noise > 0) {
    std::normal_distribution<double> g(0, o.noise * norm(sub(hi, lo)));
    for (Vec3& p : points) p = add(p, {g(rng), g(rng), g(rng)});
  }
  if (o.random_rotation) {
    // A uniformly random rotation from a random unit quaternion.
    std::normal_distribution<double> g;
    double w = g(rng), x = g(rng), y = g(rng), z = g(rng);
    const double n = std::sqrt(w * w + x * x + y * y + z * z);
    w /= n, x /= n, y /= n, z /= n;
    r = {{{1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)},
          {2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)},
          {2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)}}};
    for (Vec3& p : points) p = r(p);
  }
  return r;
}

}  // namespace

const std::vector<std::string>& analytic_shapes() {
  static const std::vector<std::string> shapes{"sphere", "torus", "two-spheres", "cube", "terrain"};
  return shapes;
}

std::vector<Vec3> sample_shape(const std::string& shape, const SampleOptions& o) {
  Rng rng(o.seed);
  std::vector<Vec3> points(o.points);
  std::uniform_real_distribution<double> u(0, 1);
  for (Vec3& p : points) {
    if (shape == "sphere") {
      p = unit_sphere_point(rng);
    } else if (shape == "torus") {
      p = torus_point(rng, 1.0, 0.35);
    } else if (shape == "two-spheres") {
      // Areas 4 pi and pi: one point in five on the inner sphere.
      p = scale(unit_sphere_point(rng), u(rng) < 0.8 ? 1.0 : 0.5);
    } else if (shape == "cube") {
      p = cube_point(rng);
    } else if (shape == "terrain") {
      p = terrain_point(rng);
    } else {
      throw std::invalid_argument("unknown shape '" + shape + "'");
    }
  }
  perturb(points, o, rng);
  return points;
}

std::vector<Vec3> sample_mesh(const core::Mesh& mesh, const SampleOptions& o, Rotation* rotation) {
  std::vector<double> cumulative;
  cumulative.reserve(mesh.triangles.size());
  double total = 0;
  for (const core::Triangle& t : mesh.triangles) {
    const Vec3 &a = mesh.vertices[t[0]], &b = mesh.vertices[t[1]], &c = mesh.vertices[t[2]];
    total += 0.5 * norm(cross(sub(b, a), sub(c, a)));
    cumulative.push_back(total);
  }
  if (!(total > 0)) throw std::invalid_argument("the mesh has no triangle of positive area to sample");
  Rng rng(o.seed);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<Vec3> points(o.points);
  for (Vec3& p : points) {
    const std::size_t i = std::min<std::size_t>(
        std::upper_bound(cumulative.begin(), cumulative.end(), u(rng) * total) - cumulative.begin(),
        cumulative.size() - 1);
    const core::Triangle& t = mesh.triangles[i];
    // Uniform point in a triangle: reflect (s, t) outside the unit simplex back into it.
    double s = u(rng), w = u(rng);
    if (s + w > 1) s = 1 - s, w = 1 - w;
    const Vec3 &a = mesh.vertices[t[0]], &b = mesh.vertices[t[1]], &c = mesh.vertices[t[2]];
    p = add(a, add(scale(sub(b, a), s), scale(sub(c, a), w)));
  }
  const Rotation applied = perturb(points, o, rng);
  if (rotation) *rotation = applied;
  return points;
}

}  // namespace convect::tools
