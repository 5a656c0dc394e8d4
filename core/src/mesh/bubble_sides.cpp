#include "convect/core/bubble_sides.hpp"

#include <algorithm>
#include <unordered_map>
#include <unordered_set>

#include "convect/core/union_find.hpp"

namespace convect::core {
std::vector<std::uint32_t> bubble_sides(const std::vector<IdTriangle>& sheets, const std::vector<IdTriangle>& bubbles) {
  // The bubbles' edges and the triangles on each (two for a closed bubble).
  std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> on_edge;
  std::vector<bool> on_bubble;  // by vertex id: the sheets' other edges are not looked up
  for (std::uint32_t i = 0; i < bubbles.size(); ++i)
    for (int k = 0; k < 3; ++k) {
      on_edge[edge_key(bubbles[i][k], bubbles[i][(k + 1) % 3])].push_back(i);
      if (bubbles[i][k] >= on_bubble.size()) on_bubble.resize(std::size_t(bubbles[i][k]) + 1, false);
      on_bubble[bubbles[i][k]] = true;
    }
  auto marked = [&](std::uint32_t v) { return v < on_bubble.size() && on_bubble[v]; };
  std::unordered_set<std::uint64_t> rim;
  for (const IdTriangle& t : sheets)
    for (int k = 0; k < 3; ++k) {
      if (!marked(t[k]) || !marked(t[(k + 1) % 3])) continue;
      const std::uint64_t key = edge_key(t[k], t[(k + 1) % 3]);
      if (on_edge.count(key)) rim.insert(key);
    }
  if (rim.empty()) return {};
  // Bubbles: joined across every edge; parts: across the edges off the rim.
  UnionFind bubble(bubbles.size()), part(bubbles.size());
  std::vector<bool> closed(bubbles.size(), true);
  for (const auto& [key, triangles] : on_edge) {
    for (std::size_t j = 1; j < triangles.size(); ++j) bubble.join(triangles[0], triangles[j]);
    if (triangles.size() != 2) {
      for (std::uint32_t i : triangles) closed[i] = false;
      continue;
    }
    if (!rim.count(key)) part.join(triangles[0], triangles[1]);
  }
  struct Part {
    std::uint32_t root;
    std::size_t size = 0;
    IdTriangle smallest;
  };
  std::unordered_map<std::uint32_t, std::vector<Part>> parts_of;  // by bubble root
  std::unordered_map<std::uint32_t, bool> bubble_closed;
  for (std::uint32_t i = 0; i < bubbles.size(); ++i) {
    const std::uint32_t b = bubble.root(i), p = part.root(i);
    bool& is_closed = bubble_closed.try_emplace(b, true).first->second;
    is_closed = is_closed && closed[i];
    std::vector<Part>& parts = parts_of[b];
    auto at = std::find_if(parts.begin(), parts.end(), [&](const Part& q) { return q.root == p; });
    if (at == parts.end()) at = parts.insert(parts.end(), Part{p, 0, sorted_ids(bubbles[i])});
    ++at->size;
    at->smallest = std::min(at->smallest, sorted_ids(bubbles[i]));
  }
  std::unordered_set<std::uint32_t> filling;  // part roots
  for (const auto& [b, parts] : parts_of) {
    if (parts.size() != 2 || !bubble_closed.at(b)) continue;
    const Part& a = parts[0];
    const Part& c = parts[1];
    const bool first = a.size != c.size ? a.size < c.size : a.smallest < c.smallest;
    filling.insert(first ? a.root : c.root);
  }
  std::vector<std::uint32_t> out;
  for (std::uint32_t i = 0; i < bubbles.size(); ++i)
    if (filling.count(part.root(i))) out.push_back(i);
  return out;
}

std::unordered_map<std::uint64_t, std::uint32_t> edge_uses(const std::vector<IdTriangle>& triangles) {
  std::unordered_map<std::uint64_t, std::uint32_t> uses;
  for (const IdTriangle& t : triangles)
    for (int k = 0; k < 3; ++k) ++uses[edge_key(t[k], t[(k + 1) % 3])];
  return uses;
}

}  // namespace convect::core
