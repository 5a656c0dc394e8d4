#include "convect/core/hole_filling.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>

#include "convect/core/bubble_sides.hpp"
#include "convect/core/union_find.hpp"

namespace convect::core {
namespace {

double area(const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 u = sub(b, a), v = sub(c, a);
  const double x = u.y * v.z - u.z * v.y, y = u.z * v.x - u.x * v.z, z = u.x * v.y - u.y * v.x;
  return 0.5 * std::sqrt(x * x + y * y + z * z);
}

/// The least-area triangulation of polygon `loop` whose diagonals are no edges already
/// (`is_edge`), over the polygon's chords in O(n^3); empty when there is none.
std::vector<IdTriangle> triangulate(const std::vector<std::uint32_t>& loop,
                                    const std::function<bool(std::uint32_t, std::uint32_t)>& is_edge,
                                    const std::function<Vec3(std::uint32_t)>& position) {
  const std::size_t n = loop.size();
  constexpr double kNone = std::numeric_limits<double>::infinity();
  auto chord_ok = [&](std::size_t i, std::size_t j) {
    return j == i + 1 || (i == 0 && j == n - 1) || !is_edge(loop[i], loop[j]);
  };
  std::vector<Vec3> p(n);
  for (std::size_t i = 0; i < n; ++i) p[i] = position(loop[i]);
  // cost[i][j]: the least area of the sub-polygon i..j (closed by chord (i, j)), split at split[i][j].
  std::vector<std::vector<double>> cost(n, std::vector<double>(n, 0));
  std::vector<std::vector<std::size_t>> split(n, std::vector<std::size_t>(n, 0));
  for (std::size_t gap = 2; gap < n; ++gap)
    for (std::size_t i = 0; i + gap < n; ++i) {
      const std::size_t j = i + gap;
      cost[i][j] = kNone;
      if (!chord_ok(i, j)) continue;
      for (std::size_t k = i + 1; k < j; ++k) {
        const double c = cost[i][k] + cost[k][j] + area(p[i], p[k], p[j]);
        if (c < cost[i][j]) cost[i][j] = c, split[i][j] = k;
      }
    }
  if (!(cost[0][n - 1] < kNone)) return {};
  std::vector<IdTriangle> out;
  std::vector<std::pair<std::size_t, std::size_t>> todo{{0, n - 1}};
  while (!todo.empty()) {
    const auto [i, j] = todo.back();
    todo.pop_back();
    if (j < i + 2) continue;
    const std::size_t k = split[i][j];
    out.push_back({loop[i], loop[k], loop[j]});
    todo.emplace_back(i, k);
    todo.emplace_back(k, j);
  }
  return out;
}

}  // namespace

std::vector<IdTriangle> hole_fillers(const std::vector<IdTriangle>& sheets,
                                     const std::function<std::uint32_t(std::uint32_t, std::uint32_t)>& others_on,
                                     const std::function<Vec3(std::uint32_t)>& position, std::size_t max_edges) {
  if (max_edges < 3) return {};
  // The sheets' components (joined across edges) and a triangle on each edge. Everything below
  // stays inside one component (a vertex two of them share counts apart in each), so that the
  // streaming engine, which decides components apart, finds the same holes.
  UnionFind components(sheets.size());
  auto root = [&](std::uint32_t i) { return components.root(i); };
  std::unordered_map<std::uint64_t, std::uint32_t> triangle_on;
  for (std::uint32_t i = 0; i < sheets.size(); ++i)
    for (int k = 0; k < 3; ++k) {
      const auto [at, fresh] = triangle_on.emplace(edge_key(sheets[i][k], sheets[i][(k + 1) % 3]), i);
      if (!fresh) components.join(i, at->second);
    }
  const std::unordered_map<std::uint64_t, std::uint32_t> uses = edge_uses(sheets);
  using Corner = std::pair<std::uint32_t, std::uint32_t>;  // component, vertex
  std::map<Corner, std::vector<std::uint32_t>> free_at;    // the other ends of its free edges
  for (const auto& [key, count] : uses) {
    const auto a = static_cast<std::uint32_t>(key >> 32), b = static_cast<std::uint32_t>(key);
    if (count != 1 || others_on(a, b) != 0) continue;
    const std::uint32_t c = root(triangle_on.at(key));
    free_at[{c, a}].push_back(b);
    free_at[{c, b}].push_back(a);
  }
  // The free edges in connected pieces; a piece is a hole when it is a simple cycle and its
  // component has a longer piece (the sheet's outer rim, which stays).
  struct Piece {
    std::uint32_t component;
    std::vector<std::uint32_t> cycle;  // a simple one's vertices in order, from its smallest
    std::size_t edges = 0;
    bool simple = true;
  };
  std::vector<Piece> pieces;
  std::set<Corner> seen;
  for (const auto& [corner, ends] : free_at) {  // by increasing id in each component
    if (!seen.insert(corner).second) continue;
    const auto [c, start] = corner;
    Piece piece{c, {}, 0, true};
    std::vector<std::uint32_t> stack{start};
    while (!stack.empty()) {
      const std::vector<std::uint32_t>& next = free_at.at({c, stack.back()});
      stack.pop_back();
      piece.simple = piece.simple && next.size() == 2;
      piece.edges += next.size();
      for (std::uint32_t w : next)
        if (seen.insert({c, w}).second) stack.push_back(w);
    }
    piece.edges /= 2;
    if (piece.simple) {  // met at its smallest vertex: in order toward the smaller neighbour
      std::uint32_t previous = start, at = std::min(ends[0], ends[1]);
      piece.cycle.push_back(start);
      while (at != start) {
        piece.cycle.push_back(at);
        const std::vector<std::uint32_t>& next = free_at.at({c, at});
        const std::uint32_t onward = next[0] == previous ? next[1] : next[0];
        previous = at;
        at = onward;
      }
    }
    pieces.push_back(std::move(piece));
  }
  std::unordered_map<std::uint32_t, std::size_t> longest;  // by component
  for (const Piece& p : pieces) longest[p.component] = std::max(longest[p.component], p.edges);
  std::vector<IdTriangle> out;
  for (const Piece& p : pieces) {
    if (!p.simple || p.edges > max_edges || p.edges >= longest.at(p.component)) continue;
    auto is_edge = [&](std::uint32_t a, std::uint32_t b) {
      const auto t = triangle_on.find(edge_key(a, b));
      return t != triangle_on.end() && root(t->second) == p.component;
    };
    const std::vector<IdTriangle> fill = triangulate(p.cycle, is_edge, position);
    out.insert(out.end(), fill.begin(), fill.end());
  }
  return out;
}

}  // namespace convect::core
