// The distance parts of mesh_quality.hpp: surface sampling, and nearest distances through CGAL's
// AABB tree (to triangles) and kd-tree (to points).
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Orthogonal_k_neighbor_search.h>
#include <CGAL/Search_traits_3.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "convect/core/error.hpp"
#include "convect/core/mesh_quality.hpp"

namespace convect::core {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Triangles = std::vector<K::Triangle_3>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<K, CGAL::AABB_triangle_primitive<K, Triangles::const_iterator>>>;
using Search = CGAL::Orthogonal_k_neighbor_search<CGAL::Search_traits_3<K>>;

K::Point_3 point(const Vec3& v) { return {v.x, v.y, v.z}; }

DistanceStats summarize(std::vector<double> d, const std::vector<Vec3>& points) {
  DistanceStats s;
  s.samples = d.size();
  if (d.empty()) return s;
  s.farthest = points[static_cast<std::size_t>(std::max_element(d.begin(), d.end()) - d.begin())];
  double sum = 0;
  for (double x : d) sum += x;
  s.mean = sum / static_cast<double>(d.size());
  const std::size_t at = std::min(d.size() - 1, static_cast<std::size_t>(0.95 * static_cast<double>(d.size())));
  std::nth_element(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(at), d.end());
  s.p95 = d[at];
  s.max = *std::max_element(d.begin(), d.end());
  return s;
}

}  // namespace

std::vector<Vec3> sample_surface(const Mesh& mesh, std::size_t count, std::uint64_t seed) {
  std::vector<Vec3> out;
  std::vector<bool> used(mesh.vertices.size(), false);
  std::vector<double> cumulative;
  cumulative.reserve(mesh.triangles.size());
  double total = 0;
  for (const Triangle& t : mesh.triangles) {
    for (std::uint32_t v : t) used[v] = true;
    total += std::sqrt(CGAL::squared_area(point(mesh.vertices[t[0]]), point(mesh.vertices[t[1]]), point(mesh.vertices[t[2]])));
    cumulative.push_back(total);
  }
  for (std::size_t v = 0; v < mesh.vertices.size(); ++v)
    if (used[v]) out.push_back(mesh.vertices[v]);
  if (total <= 0) return out;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  for (std::size_t i = 0; i < count; ++i) {
    const std::size_t k = static_cast<std::size_t>(
        std::lower_bound(cumulative.begin(), cumulative.end(), u(rng) * total) - cumulative.begin());
    const Triangle& t = mesh.triangles[std::min(k, mesh.triangles.size() - 1)];
    double a = u(rng), b = u(rng);
    if (a + b > 1) a = 1 - a, b = 1 - b;
    const Vec3 &p = mesh.vertices[t[0]], &q = mesh.vertices[t[1]], &r = mesh.vertices[t[2]];
    out.push_back({p.x + a * (q.x - p.x) + b * (r.x - p.x), p.y + a * (q.y - p.y) + b * (r.y - p.y),
                   p.z + a * (q.z - p.z) + b * (r.z - p.z)});
  }
  return out;
}

DistanceStats distances_to_mesh(const std::vector<Vec3>& points, const Mesh& mesh) {
  Triangles triangles;
  triangles.reserve(mesh.triangles.size());
  for (const Triangle& t : mesh.triangles) {
    K::Triangle_3 tri(point(mesh.vertices[t[0]]), point(mesh.vertices[t[1]]), point(mesh.vertices[t[2]]));
    if (!tri.is_degenerate()) triangles.push_back(tri);
  }
  if (triangles.empty()) throw InvalidInput("the mesh has no triangle to measure distances to");
  Tree tree(triangles.begin(), triangles.end());
  tree.accelerate_distance_queries();
  std::vector<double> d;
  d.reserve(points.size());
  for (const Vec3& p : points) d.push_back(std::sqrt(tree.squared_distance(point(p))));
  return summarize(std::move(d), points);
}

DistanceStats distances_to_points(const std::vector<Vec3>& points, const std::vector<Vec3>& targets) {
  if (targets.empty()) throw InvalidInput("no points to measure distances to");
  std::vector<K::Point_3> pts;
  pts.reserve(targets.size());
  for (const Vec3& v : targets) pts.push_back(point(v));
  Search::Tree tree(pts.begin(), pts.end());
  std::vector<double> d;
  d.reserve(points.size());
  for (const Vec3& p : points) {
    Search search(tree, point(p), 1);
    d.push_back(std::sqrt(search.begin()->second));
  }
  return summarize(std::move(d), points);
}

}  // namespace convect::core
