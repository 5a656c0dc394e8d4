#include "convect/core/mesh_components.hpp"

#include <numeric>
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

}  // namespace convect::core
