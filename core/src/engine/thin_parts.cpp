#include "convect/core/thin_parts.hpp"

#include <algorithm>
#include <unordered_map>

#include "convect/core/delaunay.hpp"

namespace convect::core {
namespace {

std::uint64_t edge_key(std::uint32_t a, std::uint32_t b) {
  return a < b ? (std::uint64_t(a) << 32 | b) : (std::uint64_t(b) << 32 | a);
}

}  // namespace

bool opens_across(const std::array<Vec3, 3>& t, int k) {
  auto point = [](const Vec3& p) { return Point(p.x, p.y, p.z); };
  return CGAL::angle(point(t[k]), point(t[(k + 2) % 3]), point(t[(k + 1) % 3])) == CGAL::OBTUSE;
}

std::vector<bool> surviving_thin_facets(const std::vector<IdTriangle>& thin, const std::vector<IdTriangle>& surface,
                                        const std::function<Vec3(std::uint32_t)>& position) {
  // The facets on each edge of a thin facet: how many are left, and which thin ones.
  struct Edge {
    std::uint32_t left = 0;
    std::vector<std::uint32_t> thin;
  };
  std::unordered_map<std::uint64_t, Edge> edges;
  edges.reserve(3 * thin.size());
  for (std::uint32_t i = 0; i < thin.size(); ++i)
    for (int k = 0; k < 3; ++k) {
      Edge& e = edges[edge_key(thin[i][k], thin[i][(k + 1) % 3])];
      ++e.left;
      e.thin.push_back(i);
    }
  for (const IdTriangle& t : surface)
    for (int k = 0; k < 3; ++k) {
      auto e = edges.find(edge_key(t[k], t[(k + 1) % 3]));
      if (e != edges.end()) ++e->second.left;
    }
  std::vector<bool> kept(thin.size(), true);
  auto corners = [&](std::uint32_t i) {
    return std::array<Vec3, 3>{position(thin[i][0]), position(thin[i][1]), position(thin[i][2])};
  };
  // Facets to test across an edge that has only them left.
  std::vector<std::uint64_t> free_edges;
  for (const auto& [key, e] : edges)
    if (e.left == 1 && e.thin.size() == 1) free_edges.push_back(key);
  while (!free_edges.empty()) {
    const std::uint64_t key = free_edges.back();
    free_edges.pop_back();
    const Edge& e = edges.at(key);
    std::uint32_t facet = 0;
    bool found = false;
    for (std::uint32_t i : e.thin)
      if (kept[i]) facet = i, found = true;
    if (e.left != 1 || !found) continue;  // the last one is a surface facet
    int k = 0;
    while (edge_key(thin[facet][k], thin[facet][(k + 1) % 3]) != key) ++k;
    if (!opens_across(corners(facet), k)) continue;
    kept[facet] = false;
    for (int j = 0; j < 3; ++j) {
      Edge& other = edges.at(edge_key(thin[facet][j], thin[facet][(j + 1) % 3]));
      if (--other.left == 1) free_edges.push_back(edge_key(thin[facet][j], thin[facet][(j + 1) % 3]));
    }
  }
  return kept;
}

void orient_sheets(std::vector<IdTriangle>& sheets) {
  // In the order of sorted vertex ids, whatever order, rotation and orientation the facets come
  // in, so that the result depends on the facets' vertices only (the streaming engine gathers
  // them in another order, and in the bounded regime from cells with scaffolding behind them).
  auto sorted = [](IdTriangle t) {
    std::sort(t.begin(), t.end());
    return t;
  };
  std::sort(sheets.begin(), sheets.end(), [&](const IdTriangle& a, const IdTriangle& b) { return sorted(a) < sorted(b); });
  std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> edges;
  edges.reserve(3 * sheets.size());
  for (std::uint32_t i = 0; i < sheets.size(); ++i)
    for (int k = 0; k < 3; ++k) edges[edge_key(sheets[i][k], sheets[i][(k + 1) % 3])].push_back(i);
  std::vector<bool> done(sheets.size(), false);
  std::vector<std::uint32_t> queue;
  auto traverses = [](const IdTriangle& t, std::uint32_t a, std::uint32_t b) {
    for (int k = 0; k < 3; ++k)
      if (t[k] == a && t[(k + 1) % 3] == b) return true;
    return false;
  };
  for (std::uint32_t root = 0; root < sheets.size(); ++root) {
    if (done[root]) continue;
    done[root] = true;
    sheets[root] = sorted(sheets[root]);
    queue.assign(1, root);
    for (std::size_t q = 0; q < queue.size(); ++q) {
      const IdTriangle t = sheets[queue[q]];
      for (int k = 0; k < 3; ++k) {
        const std::vector<std::uint32_t>& on = edges.at(edge_key(t[k], t[(k + 1) % 3]));
        if (on.size() != 2) continue;
        const std::uint32_t n = on[0] == queue[q] ? on[1] : on[0];
        if (done[n]) continue;
        done[n] = true;
        // t traverses (t[k], t[k+1]); its neighbour must traverse it backward.
        if (traverses(sheets[n], t[k], t[(k + 1) % 3])) std::swap(sheets[n][1], sheets[n][2]);
        queue.push_back(n);
      }
    }
  }
}

}  // namespace convect::core
