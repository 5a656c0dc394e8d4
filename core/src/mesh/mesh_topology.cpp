#include "convect/core/mesh_topology.hpp"

#include <algorithm>
#include <numeric>
#include <utility>
#include <vector>

namespace convect::core {

std::uint64_t count_components(const Mesh& mesh) {
  std::vector<std::uint32_t> parent(mesh.vertices.size());
  std::iota(parent.begin(), parent.end(), 0u);
  auto find = [&](std::uint32_t v) {
    while (parent[v] != v) v = parent[v] = parent[parent[v]];
    return v;
  };
  std::vector<bool> used(mesh.vertices.size(), false);
  for (const Triangle& t : mesh.triangles) {
    for (std::uint32_t v : t) used[v] = true;
    parent[find(t[1])] = find(t[0]);
    parent[find(t[2])] = find(t[0]);
  }
  std::uint64_t components = 0;
  for (std::uint32_t v = 0; v < parent.size(); ++v) components += used[v] && find(v) == v;
  return components;
}

EdgeCounts count_edges(const Mesh& mesh) {
  std::vector<std::pair<std::uint32_t, std::uint32_t>> edges;
  edges.reserve(3 * mesh.triangles.size());
  for (const Triangle& t : mesh.triangles)
    for (int i = 0; i < 3; ++i) edges.emplace_back(std::minmax(t[i], t[(i + 1) % 3]));
  std::sort(edges.begin(), edges.end());
  EdgeCounts counts;
  for (std::size_t i = 0; i < edges.size();) {
    std::size_t j = i;
    while (j < edges.size() && edges[j] == edges[i]) ++j;
    const std::size_t n = j - i;
    (n == 1 ? counts.boundary : n == 2 ? counts.manifold : counts.non_manifold) += 1;
    i = j;
  }
  return counts;
}

}  // namespace convect::core
