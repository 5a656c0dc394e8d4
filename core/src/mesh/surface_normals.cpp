#include "convect/core/surface_normals.hpp"

#include <algorithm>
#include <cmath>

namespace convect::core {
namespace {

bool less(const Vec3& a, const Vec3& b) {
  return a.x != b.x ? a.x < b.x : a.y != b.y ? a.y < b.y : a.z < b.z;
}

}  // namespace

Vec3 fan_normal(std::vector<std::array<Vec3, 3>>& triangles) {
  // Each triangle starts at its smallest corner (a rotation keeps its orientation), then the
  // triangles are sorted: the sum no longer depends on the order the caller found them in.
  for (auto& t : triangles) std::rotate(t.begin(), std::min_element(t.begin(), t.end(), less), t.end());
  std::sort(triangles.begin(), triangles.end(), [](const std::array<Vec3, 3>& a, const std::array<Vec3, 3>& b) {
    return std::lexicographical_compare(a.begin(), a.end(), b.begin(), b.end(), less);
  });
  Vec3 n{0, 0, 0};
  for (const auto& t : triangles) n = add(n, cross(sub(t[1], t[0]), sub(t[2], t[0])));
  const double length = norm(n);
  if (!(length > 0)) return {0, 0, 0};
  return {n.x / length, n.y / length, n.z / length};
}

namespace {

/// Writes the normal of every vertex `wanted` marks (every vertex when it is empty) into
/// `normals`: the triangles of those vertices in one flat array (counting sort by vertex), then
/// one fan at a time through a reused buffer.
void fan_normals(const std::vector<Vec3>& vertices, const std::vector<Triangle>& triangles,
                 const std::vector<bool>& wanted, std::vector<Vec3>& normals) {
  const std::size_t n = vertices.size();
  auto asked = [&](std::uint32_t v) { return wanted.empty() || wanted[v]; };
  std::vector<std::uint32_t> start(n + 1, 0);
  for (const Triangle& t : triangles)
    for (std::uint32_t v : t) start[v + 1] += asked(v);
  for (std::size_t v = 0; v < n; ++v) start[v + 1] += start[v];
  std::vector<std::uint32_t> incident(start[n]), fill(start.begin(), start.end() - 1);
  for (std::uint32_t i = 0; i < triangles.size(); ++i)
    for (std::uint32_t v : triangles[i])
      if (asked(v)) incident[fill[v]++] = i;
  std::vector<std::array<Vec3, 3>> fan;
  for (std::uint32_t v = 0; v < n; ++v) {
    if (!asked(v)) continue;
    normals[v] = Vec3{0, 0, 0};
    if (start[v] == start[v + 1]) continue;
    fan.clear();
    for (std::uint32_t k = start[v]; k < start[v + 1]; ++k) {
      const Triangle& t = triangles[incident[k]];
      fan.push_back({vertices[t[0]], vertices[t[1]], vertices[t[2]]});
    }
    normals[v] = fan_normal(fan);
  }
}

}  // namespace

std::vector<Vec3> vertex_normals(const std::vector<Vec3>& vertices, const std::vector<Triangle>& triangles) {
  std::vector<Vec3> normals(vertices.size());
  fan_normals(vertices, triangles, {}, normals);
  return normals;
}

std::vector<Vec3> vertex_normals(const Mesh& mesh) { return vertex_normals(mesh.vertices, mesh.triangles); }

void update_vertex_normals(const Mesh& mesh, const std::vector<std::uint32_t>& changed, std::vector<Vec3>& normals) {
  normals.resize(mesh.vertices.size(), Vec3{0, 0, 0});
  if (changed.empty()) return;
  std::vector<bool> wanted(mesh.vertices.size(), false);
  for (std::uint32_t v : changed) wanted[v] = true;
  fan_normals(mesh.vertices, mesh.triangles, wanted, normals);
}

}  // namespace convect::core
