#pragma once
// Seeded point sets for engine tests.
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "convect/core/geometry_types.hpp"
#include "convect/core/point_reader.hpp"
#include "test_config.hpp"

namespace convect::test {

using core::Vec3;

inline std::vector<Vec3> random_in_cube(std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<Vec3> p(n);
  for (Vec3& q : p) q = {u(rng), u(rng), u(rng)};
  return p;
}

/// Points on a torus (radii R, r) with optional Gaussian noise.
inline std::vector<Vec3> random_on_torus(std::size_t n, unsigned seed, double R = 1.0, double r = 0.35,
                                         double noise = 0) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> angle(0, 2 * M_PI);
  std::normal_distribution<double> g(0, noise > 0 ? noise : 1);
  std::vector<Vec3> p(n);
  for (Vec3& q : p) {
    const double a = angle(rng), b = angle(rng);
    q = {(R + r * std::cos(b)) * std::cos(a), (R + r * std::cos(b)) * std::sin(a), r * std::sin(b)};
    if (noise > 0) q = {q.x + noise * g(rng), q.y + noise * g(rng), q.z + noise * g(rng)};
  }
  return p;
}

inline std::vector<Vec3> random_on_sphere(std::size_t n, unsigned seed, double radius = 1.0) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0, 1);
  std::vector<Vec3> p(n);
  for (Vec3& q : p) {
    double x = g(rng), y = g(rng), z = g(rng), l = std::sqrt(x * x + y * y + z * z);
    q = {radius * x / l, radius * y / l, radius * z / l};
  }
  return p;
}

/// A nearly flat random patch: z = small noise over the unit square (open surface, thin parts).
inline std::vector<Vec3> random_patch(std::size_t n, unsigned seed, double thickness) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0, 1), t(-thickness, thickness);
  std::vector<Vec3> p(n);
  for (Vec3& q : p) q = {u(rng), u(rng), t(rng)};
  return p;
}

/// The points of a regular n*n*n grid with unit spacing (maximally degenerate Delaunay).
inline std::vector<Vec3> grid(int n) {
  std::vector<Vec3> p;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) p.push_back({double(i), double(j), double(k)});
  return p;
}

/// The points of a regular grid on the surface of a cube of side n (a cube sampled on a grid).
inline std::vector<Vec3> cube_surface_grid(int n) {
  std::vector<Vec3> p;
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= n; ++j)
      for (int k = 0; k <= n; ++k)
        if (i == 0 || j == 0 || k == 0 || i == n || j == n || k == n) p.push_back({double(i), double(j), double(k)});
  return p;
}

/// Every integer point on the sphere x^2 + y^2 + z^2 = r2: exactly cospherical points.
inline std::vector<Vec3> integer_sphere(int r2) {
  std::vector<Vec3> p;
  const int r = static_cast<int>(std::sqrt(double(r2))) + 1;
  for (int x = -r; x <= r; ++x)
    for (int y = -r; y <= r; ++y)
      for (int z = -r; z <= r; ++z)
        if (x * x + y * y + z * z == r2) p.push_back({double(x), double(y), double(z)});
  return p;
}

inline std::vector<Vec3> dataset(const std::string& name) {
  return core::read_all_points(std::string(CONVECT_DATASETS_DIR) + "/" + name).points;
}

}  // namespace convect::test
