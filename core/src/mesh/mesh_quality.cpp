#include "convect/core/mesh_quality.hpp"

#include <algorithm>
#include <array>
#include <numeric>
#include <tuple>
#include <utility>

#include "convect/core/mesh_topology.hpp"

namespace convect::core {
namespace {

bool degenerate(const Mesh& m, const Triangle& t) {
  if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) return true;
  const Vec3 n = cross(sub(m.vertices[t[1]], m.vertices[t[0]]), sub(m.vertices[t[2]], m.vertices[t[0]]));
  return dot(n, n) == 0;
}

/// Counts the vertices whose incident triangles form more than one fan: for each vertex, the
/// edges opposite it in its triangles (its link) are joined by a small union-find.
std::uint64_t count_non_manifold_vertices(const Mesh& m) {
  const std::size_t n = m.vertices.size();
  std::vector<std::uint32_t> start(n + 1, 0);
  for (const Triangle& t : m.triangles)
    for (std::uint32_t v : t) ++start[v + 1];
  std::partial_sum(start.begin(), start.end(), start.begin());
  std::vector<std::uint32_t> incident(start.back()), fill(start.begin(), start.end() - 1);
  for (std::uint32_t i = 0; i < m.triangles.size(); ++i)
    for (std::uint32_t v : m.triangles[i]) incident[fill[v]++] = i;
  std::uint64_t count = 0;
  std::vector<std::uint32_t> link, parent;
  for (std::uint32_t v = 0; v < n; ++v) {
    if (start[v] == start[v + 1]) continue;
    link.clear();
    for (std::uint32_t k = start[v]; k < start[v + 1]; ++k)
      for (std::uint32_t w : m.triangles[incident[k]])
        if (w != v) link.push_back(w);
    std::sort(link.begin(), link.end());
    link.erase(std::unique(link.begin(), link.end()), link.end());
    parent.resize(link.size());
    std::iota(parent.begin(), parent.end(), 0u);
    auto find = [&](std::uint32_t i) {
      while (parent[i] != i) i = parent[i] = parent[parent[i]];
      return i;
    };
    auto index = [&](std::uint32_t w) {
      return static_cast<std::uint32_t>(std::lower_bound(link.begin(), link.end(), w) - link.begin());
    };
    std::size_t fans = link.size();
    for (std::uint32_t k = start[v]; k < start[v + 1]; ++k) {
      const Triangle& t = m.triangles[incident[k]];
      std::array<std::uint32_t, 2> other{};
      int o = 0;
      for (std::uint32_t w : t)
        if (w != v && o < 2) other[o++] = w;
      if (o < 2) continue;  // a degenerate triangle through v twice
      const std::uint32_t a = find(index(other[0])), b = find(index(other[1]));
      if (a != b) {
        parent[a] = b;
        --fans;
      }
    }
    count += fans > 1;
  }
  return count;
}

}  // namespace

std::uint64_t triangles_not_in(const Mesh& a, const Mesh& b) {
  using Key = std::array<double, 9>;
  auto keys = [](const Mesh& m) {
    std::vector<Key> out;
    out.reserve(m.triangles.size());
    for (const Triangle& t : m.triangles) {
      std::array<Vec3, 3> p{m.vertices[t[0]], m.vertices[t[1]], m.vertices[t[2]]};
      auto less = [](const Vec3& u, const Vec3& v) { return std::tie(u.x, u.y, u.z) < std::tie(v.x, v.y, v.z); };
      std::rotate(p.begin(), std::min_element(p.begin(), p.end(), less), p.end());
      out.push_back({p[0].x, p[0].y, p[0].z, p[1].x, p[1].y, p[1].z, p[2].x, p[2].y, p[2].z});
    }
    std::sort(out.begin(), out.end());
    return out;
  };
  const std::vector<Key> ka = keys(a), kb = keys(b);
  std::uint64_t missing = 0;
  auto j = kb.begin();
  for (const Key& k : ka) {
    while (j != kb.end() && *j < k) ++j;
    if (j != kb.end() && *j == k) {
      ++j;
    } else {
      ++missing;
    }
  }
  return missing;
}

MeshQuality evaluate_mesh(const Mesh& m) {
  MeshQuality q;
  q.triangles = m.triangles.size();
  std::vector<bool> used(m.vertices.size(), false);
  std::vector<std::array<std::uint32_t, 3>> sorted;
  sorted.reserve(m.triangles.size());
  for (const Triangle& t : m.triangles) {
    for (std::uint32_t v : t) used[v] = true;
    q.degenerate_triangles += degenerate(m, t);
    std::array<std::uint32_t, 3> s{t[0], t[1], t[2]};
    std::sort(s.begin(), s.end());
    sorted.push_back(s);
    const Vec3 &a = m.vertices[t[0]], &b = m.vertices[t[1]], &c = m.vertices[t[2]];
    q.signed_volume += dot(a, cross(b, c)) / 6;
  }
  q.vertices = static_cast<std::uint64_t>(std::count(used.begin(), used.end(), true));
  std::sort(sorted.begin(), sorted.end());
  q.duplicate_triangles = static_cast<std::uint64_t>(sorted.end() - std::unique(sorted.begin(), sorted.end()));

  // Directed edges sorted by their undirected key: a two-triangle edge is consistent when its
  // two triangles traverse it in opposite directions.
  struct Directed {
    std::uint32_t lo, hi;
    bool forward;
  };
  std::vector<Directed> edges;
  edges.reserve(3 * m.triangles.size());
  for (const Triangle& t : m.triangles)
    for (int i = 0; i < 3; ++i) {
      const std::uint32_t a = t[i], b = t[(i + 1) % 3];
      edges.push_back({std::min(a, b), std::max(a, b), a < b});
    }
  std::sort(edges.begin(), edges.end(),
            [](const Directed& x, const Directed& y) { return std::tie(x.lo, x.hi) < std::tie(y.lo, y.hi); });
  for (std::size_t i = 0; i < edges.size();) {
    std::size_t j = i;
    while (j < edges.size() && edges[j].lo == edges[i].lo && edges[j].hi == edges[i].hi) ++j;
    ++q.edges;
    const std::size_t n = j - i;
    if (n == 1) ++q.boundary_edges;
    if (n > 2) ++q.non_manifold_edges;
    if (n == 2 && edges[i].forward == edges[i + 1].forward) ++q.inconsistent_edges;
    i = j;
  }
  q.non_manifold_vertices = count_non_manifold_vertices(m);
  q.components = count_components(m);
  q.euler_characteristic =
      static_cast<std::int64_t>(q.vertices) - static_cast<std::int64_t>(q.edges) + static_cast<std::int64_t>(q.triangles);
  return q;
}

}  // namespace convect::core
