#include "convect/core/surface_smoothing.hpp"

#include "convect/core/error.hpp"

#include <algorithm>
#include <cmath>
#include <future>
#include <string>
#include <utility>

namespace convect::core {
namespace {

/// The eigenvalues (ascending) and unit eigenvectors of a symmetric 3x3 matrix, by Jacobi
/// rotations (exact enough for a plane's normal, and the same bits wherever it runs).
struct Eigen3 {
  std::array<double, 3> value;
  std::array<Vec3, 3> vector;
};

Eigen3 symmetric_eigen(std::array<std::array<double, 3>, 3> a) {
  std::array<std::array<double, 3>, 3> v{{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}};
  const double scale = a[0][0] * a[0][0] + a[1][1] * a[1][1] + a[2][2] * a[2][2] + 2 * (a[0][1] * a[0][1] + a[0][2] * a[0][2] + a[1][2] * a[1][2]);
  for (int sweep = 0; sweep < 50; ++sweep) {
    // Converged once what is left off the diagonal is below rounding (quadratic: a few sweeps).
    const double off = a[0][1] * a[0][1] + a[0][2] * a[0][2] + a[1][2] * a[1][2];
    if (off <= 1e-30 * scale) break;
    for (int p = 0; p < 2; ++p)
      for (int q = p + 1; q < 3; ++q) {
        if (a[p][q] == 0) continue;
        const double theta = (a[q][q] - a[p][p]) / (2 * a[p][q]);
        const double t = (theta >= 0 ? 1 : -1) / (std::abs(theta) + std::sqrt(theta * theta + 1));
        const double c = 1 / std::sqrt(t * t + 1), s = t * c;
        for (int k = 0; k < 3; ++k) {
          const double x = a[k][p], y = a[k][q];
          a[k][p] = c * x - s * y;
          a[k][q] = s * x + c * y;
        }
        for (int k = 0; k < 3; ++k) {
          const double x = a[p][k], y = a[q][k];
          a[p][k] = c * x - s * y;
          a[q][k] = s * x + c * y;
        }
        for (int k = 0; k < 3; ++k) {
          const double x = v[k][p], y = v[k][q];
          v[k][p] = c * x - s * y;
          v[k][q] = s * x + c * y;
        }
      }
  }
  std::array<int, 3> order{0, 1, 2};
  std::sort(order.begin(), order.end(), [&](int i, int j) { return a[i][i] < a[j][j]; });
  Eigen3 e;
  for (int n = 0; n < 3; ++n) {
    const int i = order[n];
    e.value[n] = a[i][i];
    e.vector[n] = {v[0][i], v[1][i], v[2][i]};
  }
  return e;
}

Vec3 area_vector(const Vec3& a, const Vec3& b, const Vec3& c) { return cross(sub(b, a), sub(c, a)); }

}  // namespace

std::optional<PlaneFit> fit_plane(const std::vector<Vec3>& nearest) {
  if (nearest.size() < 3) return std::nullopt;
  Vec3 centroid;
  for (const Vec3& p : nearest) centroid = add(centroid, p);
  centroid = scale(centroid, 1.0 / static_cast<double>(nearest.size()));
  std::array<std::array<double, 3>, 3> spread{};
  for (const Vec3& p : nearest) {
    const Vec3 d = sub(p, centroid);
    const std::array<double, 3> c{d.x, d.y, d.z};
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) spread[i][j] += c[i] * c[j];
  }
  const Eigen3 e = symmetric_eigen(spread);
  // A normal only where the least spread stands apart: not along a line (the two least about 0),
  // not a ball (the two least about equal), to a relative 1e-9 of the rotations' rounding.
  constexpr double kRelative = 1e-9;
  if (!(e.value[1] > kRelative * e.value[2]) || !(e.value[1] - e.value[0] > kRelative * e.value[1])) return std::nullopt;
  return PlaneFit{centroid, e.vector[0], std::sqrt(std::max(e.value[0], 0.0) / static_cast<double>(nearest.size()))};
}

Vec3 plane_fit_projection(const Vec3& v, const std::vector<Vec3>& nearest) {
  const std::optional<PlaneFit> plane = fit_plane(nearest);
  return plane ? project(v, *plane) : v;
}

double smoothing_radius(double spacing) {
  if (!(spacing > 0))
    throw InvalidInput("the smoothing fits planes within " + std::to_string(int(kSmoothingRadiusSpacings)) +
                       " thinning spacings: it needs the points thinned (here the noise is thin and none were; "
                       "--min-spacing S thins them)");
  return kSmoothingRadiusSpacings * spacing;
}

std::vector<Vec3> nearest_within(const std::vector<const KNearest*>& trees, const Vec3& v, int k, double radius) {
  // The k nearest of all are among the k nearest of each tree.
  const KNearest::Coords q{v.x, v.y, v.z};
  std::vector<std::pair<double, KNearest::Coords>> found;
  for (const KNearest* tree : trees)
    for (const KNearest::Coords& p : tree->nearest(q, k)) found.emplace_back(squared_distance(q, p), p);
  std::sort(found.begin(), found.end());
  std::vector<Vec3> nearest;
  for (std::size_t n = 0; n < found.size() && n < static_cast<std::size_t>(k); ++n) {
    if (found[n].first > radius * radius) break;
    nearest.push_back({found[n].second[0], found[n].second[1], found[n].second[2]});
  }
  return nearest;
}

bool may_move(std::uint32_t v, const std::vector<Triangle>& fan, const std::function<Vec3(std::uint32_t)>& before,
              const std::function<Vec3(std::uint32_t)>& target, const std::function<Corner(std::uint32_t)>& where) {
  const Vec3 moved = target(v);
  for (const Triangle& t : fan) {
    std::array<Vec3, 3> old;
    for (int i = 0; i < 3; ++i) old[i] = before(t[i]);
    const Vec3 normal = area_vector(old[0], old[1], old[2]);
    // Each other corner's possible positions: one or two.
    std::array<std::array<Vec3, 2>, 3> at;
    std::array<int, 3> choices{};
    for (int i = 0; i < 3; ++i) {
      if (t[i] == v) {
        at[i] = {moved, moved};
        choices[i] = 1;
        continue;
      }
      const Corner c = where(t[i]);
      at[i][0] = c == Corner::target ? target(t[i]) : old[i];
      choices[i] = 1;
      if (c == Corner::either) {
        at[i][1] = target(t[i]);
        if (at[i][1] != at[i][0]) choices[i] = 2;
      }
    }
    for (int a = 0; a < choices[0]; ++a)
      for (int b = 0; b < choices[1]; ++b)
        for (int c = 0; c < choices[2]; ++c)
          if (!(dot(normal, area_vector(at[0][a], at[1][b], at[2][c])) > 0)) return false;
  }
  return true;
}

bool moves_in_first_pass(std::uint32_t v, const std::vector<Triangle>& fan, const std::function<Vec3(std::uint32_t)>& before,
                         const std::function<Vec3(std::uint32_t)>& target) {
  return target(v) != before(v) && may_move(v, fan, before, target, [](std::uint32_t) { return Corner::either; });
}

bool moves_in_second_pass(std::uint32_t v, const std::vector<Triangle>& fan, const std::function<Vec3(std::uint32_t)>& before,
                          const std::function<Vec3(std::uint32_t)>& target, const std::function<bool(std::uint32_t)>& first) {
  return target(v) != before(v) &&
         may_move(v, fan, before, target, [&](std::uint32_t u) { return first(u) ? Corner::target : Corner::either; });
}

SmoothingCounts smooth_vertices(const std::vector<Triangle>& triangles, const std::function<Vec3(std::uint32_t)>& target,
                                std::vector<Vec3>& positions) {
  // The triangles around each vertex, as offsets into one list.
  const std::size_t n = positions.size();
  std::vector<std::uint32_t> start(n + 1, 0);
  for (const Triangle& t : triangles)
    for (std::uint32_t v : t) ++start[v + 1];
  for (std::size_t v = 0; v < n; ++v) start[v + 1] += start[v];
  std::vector<std::uint32_t> around(start[n]);
  std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
  for (std::uint32_t i = 0; i < triangles.size(); ++i)
    for (std::uint32_t v : triangles[i]) around[fill[v]++] = i;
  auto fan = [&](std::uint32_t v) {
    std::vector<Triangle> f;
    for (std::uint32_t k = start[v]; k < start[v + 1]; ++k) f.push_back(triangles[around[k]]);
    return f;
  };

  std::vector<Vec3> goal(positions);
  std::vector<std::uint32_t> used;
  for (std::uint32_t v = 0; v < n; ++v)
    if (start[v] != start[v + 1]) used.push_back(v);
  // The targets, on two threads: half of them on another.
  const std::size_t half = used.size() / 2;
  auto aim = [&](std::size_t from, std::size_t to) {
    for (std::size_t i = from; i < to; ++i) goal[used[i]] = target(used[i]);
  };
  std::future<void> other = std::async(std::launch::async, aim, half, used.size());
  aim(0, half);
  other.get();
  auto before = [&](std::uint32_t v) { return positions[v]; };
  auto at_goal = [&](std::uint32_t v) { return goal[v]; };
  std::vector<char> first(n, 0);
  for (std::uint32_t v : used) first[v] = moves_in_first_pass(v, fan(v), before, at_goal);
  auto moved_first = [&](std::uint32_t u) { return first[u] != 0; };
  SmoothingCounts counts;
  std::vector<std::uint32_t> movers;
  for (std::uint32_t v : used) {
    if (goal[v] == positions[v]) continue;
    if (first[v] || moves_in_second_pass(v, fan(v), before, at_goal, moved_first)) {
      movers.push_back(v);
    } else {
      ++counts.held;
    }
  }
  for (std::uint32_t v : movers) positions[v] = goal[v];
  counts.moved = movers.size();
  return counts;
}

}  // namespace convect::core
