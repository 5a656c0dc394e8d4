#include "convect/core/manifold_split.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <string>
#include <vector>

#include "convect/core/error.hpp"

namespace convect::core {
namespace {

/// A triangle's use of an undirected edge lo < hi, in the bucket of lo: hi in the high 32 bits,
/// then the triangle and whether it traverses lo -> hi (so that a bucket sorts by hi as integers).
using EdgeUse = std::uint64_t;
std::uint32_t high_end(EdgeUse u) { return static_cast<std::uint32_t>(u >> 32); }
std::uint32_t triangle_of(EdgeUse u) { return static_cast<std::uint32_t>(u) >> 1; }
bool forward(EdgeUse u) { return (u & 1) != 0; }

std::uint32_t third_vertex(const Triangle& t, std::uint32_t lo, std::uint32_t hi) {
  for (std::uint32_t v : t)
    if (v != lo && v != hi) return v;
  return lo;
}

}  // namespace

std::vector<std::pair<std::size_t, std::size_t>> continuing_pairs(const Vec3& a, const Vec3& b,
                                                                  const std::vector<EdgeTriangle>& around) {
  std::vector<std::pair<std::size_t, std::size_t>> pairs;
  if (around.size() == 2) {
    if (around[0].forward != around[1].forward) pairs.emplace_back(0, 1);
    return pairs;
  }
  if (around.size() < 3) return pairs;
  // Order the triangles by angle around the axis a -> b. A forward triangle's normal,
  // axis x (apex - a), faces increasing angles; a backward one's faces decreasing angles. A
  // backward triangle followed by a forward one bounds an inside wedge: the two are the same
  // solid's surface continuing across the edge. (With the axis reversed, the order and the
  // directions both reverse: the same pairs.)
  const Vec3 axis = sub(b, a);
  const double axis2 = dot(axis, axis);
  auto perpendicular = [&](const Vec3& apex) {
    const Vec3 w = sub(apex, a);
    const double s = dot(w, axis) / axis2;
    return Vec3{w.x - s * axis.x, w.y - s * axis.y, w.z - s * axis.z};
  };
  const Vec3 e1 = perpendicular(around[0].apex), e2 = cross(axis, e1);
  std::vector<std::pair<double, std::size_t>> order;
  for (std::size_t k = 0; k < around.size(); ++k) {
    const Vec3 w = perpendicular(around[k].apex);
    order.emplace_back(std::atan2(dot(w, e2), dot(w, e1)), k);
  }
  std::sort(order.begin(), order.end());
  for (std::size_t k = 0; k < order.size(); ++k) {
    const std::size_t here = order[k].second, next = order[(k + 1) % order.size()].second;
    if (!around[here].forward && around[next].forward) pairs.emplace_back(here, next);
  }
  return pairs;
}

std::vector<std::pair<std::size_t, std::size_t>> pinch_pairs(const std::vector<EdgeTriangle>& around,
                                                            const std::vector<std::pair<std::size_t, std::size_t>>& pairs) {
  // continuing_pairs gives (backward, forward) pairs. Joining each backward use with the other
  // forward one cuts the fan that passed the edge twice into two fans, each passing it once; a
  // use left alone (the edge on the rim of one sheet) is joined with the one of the pair that it
  // can continue, the other left alone instead.
  if (around.size() == 4 && pairs.size() == 2)
    return {{pairs[0].first, pairs[1].second}, {pairs[1].first, pairs[0].second}};
  if (around.size() == 3 && pairs.size() == 1) {
    const std::size_t alone = 3 - pairs[0].first - pairs[0].second;
    if (around[alone].forward) return {{pairs[0].first, alone}};
    return {{alone, pairs[0].second}};
  }
  return pairs;
}

SplitCounts split_non_manifold(Mesh& m) {
  SplitCounts counts;
  if (m.triangles.size() >= (std::size_t(1) << 31))  // an edge use packs 2 * triangle + 1 in 32 bits
    throw InvalidInput("the manifold split takes at most 2^31 - 1 triangles, not " + std::to_string(m.triangles.size()));
  // The edge uses grouped by edge: bucketed by their lower vertex, each bucket sorted by the
  // higher one (a few uses per vertex, where sorting them all would cost n log n).
  const std::uint32_t n = static_cast<std::uint32_t>(m.vertices.size());
  std::vector<std::uint32_t> start(n + 1, 0);
  for (const Triangle& t : m.triangles)
    for (int k = 0; k < 3; ++k)
      if (t[k] != t[(k + 1) % 3]) ++start[std::min(t[k], t[(k + 1) % 3]) + 1];
  std::partial_sum(start.begin(), start.end(), start.begin());
  std::vector<EdgeUse> uses(start.back());
  {
    std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
    for (std::uint32_t i = 0; i < m.triangles.size(); ++i)
      for (int k = 0; k < 3; ++k) {
        const std::uint32_t a = m.triangles[i][k], b = m.triangles[i][(k + 1) % 3];
        if (a != b) uses[fill[std::min(a, b)]++] = (EdgeUse(std::max(a, b)) << 32) | (EdgeUse(i) << 1) | (a < b);
      }
  }
  for (std::uint32_t v = 0; v < n; ++v) std::sort(uses.begin() + start[v], uses.begin() + start[v + 1]);
  // The uses of edge (lo, uses[i]'s high end): uses[i, end).
  auto edge_end = [&](std::uint32_t lo, std::size_t i) {
    std::size_t j = i;
    while (j < start[lo + 1] && high_end(uses[j]) == high_end(uses[i])) ++j;
    return j;
  };

  // Corners (3 * triangle + k) joined across the edges where two triangles continue each other.
  std::vector<std::uint32_t> parent(3 * m.triangles.size());
  auto find = [&](std::uint32_t c) {
    while (parent[c] != c) c = parent[c] = parent[parent[c]];
    return c;
  };
  auto corner = [&](std::uint32_t t, std::uint32_t v) {
    const Triangle& tri = m.triangles[t];
    return 3 * t + (tri[0] == v ? 0u : tri[1] == v ? 1u : 2u);
  };
  auto join = [&](std::uint32_t lo, EdgeUse x, EdgeUse y) {
    for (std::uint32_t v : {lo, high_end(x)}) parent[find(corner(triangle_of(x), v))] = find(corner(triangle_of(y), v));
  };
  // The edges of three or more triangles: lo, the first use, and continuing_pairs' answer.
  struct Shared {
    std::uint32_t lo;
    std::size_t first;
    std::vector<EdgeTriangle> around;
    std::vector<std::pair<std::size_t, std::size_t>> pairs;
  };
  std::vector<Shared> shared;
  // Joins across every edge; the first time, also finds the edges of three or more triangles.
  auto join_all = [&](bool first_time) {
    std::iota(parent.begin(), parent.end(), 0u);
    for (std::uint32_t lo = 0; lo < n; ++lo)
      for (std::size_t i = start[lo], j; i < start[lo + 1]; i = j) {
        j = edge_end(lo, i);
        // Nearly every edge: continuing_pairs' answer without its geometry.
        if (j - i == 2 && forward(uses[i]) != forward(uses[i + 1])) join(lo, uses[i], uses[i + 1]);
        if (j - i <= 2 || !first_time) continue;
        const std::uint32_t hi = high_end(uses[i]);
        Shared e{lo, i, {}, {}};
        for (std::size_t k = i; k < j; ++k)
          e.around.push_back({forward(uses[k]), m.vertices[third_vertex(m.triangles[triangle_of(uses[k])], lo, hi)]});
        e.pairs = continuing_pairs(m.vertices[lo], m.vertices[hi], e.around);
        shared.push_back(std::move(e));
      }
    for (const Shared& e : shared)
      for (const auto& [x, y] : e.pairs) join(e.lo, uses[e.first + x], uses[e.first + y]);
  };
  join_all(true);
  counts.paired_edges = shared.size();
  // A pinched edge: one fan at each end holds all its triangles (a tube squeezed to the edge);
  // pinch_pairs cuts those fans, and the corners are joined again.
  auto one_fan = [&](const Shared& e, std::uint32_t v) {
    const std::uint32_t g = find(corner(triangle_of(uses[e.first]), v));
    for (std::size_t k = 1; k < e.around.size(); ++k)
      if (find(corner(triangle_of(uses[e.first + k]), v)) != g) return false;
    return true;
  };
  for (Shared& e : shared) {
    if (!one_fan(e, e.lo) || !one_fan(e, high_end(uses[e.first]))) continue;
    auto pinched = pinch_pairs(e.around, e.pairs);
    if (pinched == e.pairs) continue;
    e.pairs = std::move(pinched);
    ++counts.pinched_edges;
  }
  if (counts.pinched_edges > 0) join_all(false);

  // One vertex per group of corners: the first group of a vertex keeps it, the others get copies.
  const std::uint32_t none = std::numeric_limits<std::uint32_t>::max();
  std::vector<std::uint32_t> group_vertex(parent.size(), none);
  std::vector<bool> taken(m.vertices.size(), false);
  for (std::uint32_t t = 0; t < m.triangles.size(); ++t)
    for (std::uint32_t k = 0; k < 3; ++k) {
      const std::uint32_t v = m.triangles[t][k];
      std::uint32_t& out = group_vertex[find(3 * t + k)];
      if (out == none) {
        if (!taken[v]) {
          taken[v] = true;
          out = v;
        } else {
          out = static_cast<std::uint32_t>(m.vertices.size());
          m.vertices.push_back(m.vertices[v]);
          counts.copies_of.push_back(v);
          if (!m.normals.empty()) m.normals.push_back(m.normals[v]);
          ++counts.added_vertices;
        }
      }
    }
  // Only an edge of three or more triangles can still be one: the split gives the uses of every
  // other edge the same two ends.
  std::vector<std::pair<std::uint32_t, std::uint32_t>> ends;
  for (const Shared& e : shared) {
    const std::uint32_t lo = e.lo;
    ends.clear();
    for (std::size_t k = e.first, j = edge_end(lo, e.first); k < j; ++k) {
      const std::uint32_t t = triangle_of(uses[k]);
      ends.emplace_back(std::minmax(group_vertex[find(corner(t, lo))], group_vertex[find(corner(t, high_end(uses[k])))]));
    }
    std::sort(ends.begin(), ends.end());
    for (std::size_t a = 0; a < ends.size();) {
      std::size_t b = a;
      while (b < ends.size() && ends[b] == ends[a]) ++b;
      counts.remaining_non_manifold_edges += b - a > 2;
      a = b;
    }
  }
  for (std::uint32_t t = 0; t < m.triangles.size(); ++t)
    for (std::uint32_t k = 0; k < 3; ++k) m.triangles[t][k] = group_vertex[find(3 * t + k)];
  return counts;
}

}  // namespace convect::core
