#include "convect/core/hole_filling.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <unordered_map>
#include <unordered_set>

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

/// Each edge's sheet triangles (the first two, by index) and their count.
struct OnEdge {
  std::uint32_t first, second, count;
};
OnEdge on_edge_of(const TriangleEdges& edges, std::uint32_t e) {
  const std::uint32_t count = edges.count(e), first = edges.on[edges.start[e]];
  return {first, count > 1 ? edges.on[edges.start[e] + 1] : first, count};
}

/// Whether each sheet triangle of the components `wanted` names (by a triangle of theirs) is to
/// be read reversed, so that triangles across an edge of two go through it in opposite
/// directions: breadth first from each component's triangle of least sorted ids, across its edges
/// in sorted order, so that where a component is not orientable the edges left inconsistent
/// depend on neither the order nor the rotation of `sheets`.
std::vector<bool> orientation(const std::vector<IdTriangle>& sheets, const TriangleEdges& edges,
                              const std::function<bool(std::uint32_t)>& wanted) {
  const std::vector<std::uint32_t> across = edges.across();
  std::vector<bool> flipped(sheets.size(), false), seen(sheets.size(), false);
  std::vector<std::uint32_t> queue;
  for (std::uint32_t start : order_by_sorted_ids(sheets)) {
    if (seen[start] || !wanted(start)) continue;
    seen[start] = true;
    queue.assign(1, start);
    for (std::size_t q = 0; q < queue.size(); ++q) {
      const std::uint32_t t = queue[q];
      // Its sides by edge number are its edges by key: (s0, s1), (s0, s2), (s1, s2) of its sorted ids.
      std::array<std::pair<std::uint32_t, std::uint32_t>, 3> by_key;  // edge, side
      for (std::uint32_t k = 0; k < 3; ++k) by_key[k] = {edges.edge_of[3 * t + k], 3 * t + k};
      std::sort(by_key.begin(), by_key.end());
      for (const auto& [n, side] : by_key) {
        const auto [a, b] = edges.ends(n);
        const std::uint32_t u = across[side];
        if (u == TriangleEdges::kNone || seen[u]) continue;
        // u is read reversed when it goes through the edge as t is read.
        flipped[u] = traverses(sheets[u], a, b) == (traverses(sheets[t], a, b) != flipped[t]);
        seen[u] = true;
        queue.push_back(u);
      }
    }
  }
  return flipped;
}

constexpr std::uint32_t kNoVertex = std::numeric_limits<std::uint32_t>::max();

}  // namespace

std::vector<IdTriangle> hole_fillers(const std::vector<IdTriangle>& sheets,
                                     const std::function<std::uint32_t(std::uint32_t, std::uint32_t)>& others_on,
                                     const std::function<Vec3(std::uint32_t)>& position, std::size_t max_edges,
                                     const EdgeTest& continues) {
  if (max_edges < 3) return {};
  // The sheets' components (joined across edges) and the triangles on each edge. Everything below
  // stays inside one component (a vertex two of them share counts apart in each), so that the
  // streaming engine, which decides components apart, finds the same holes.
  const TriangleEdges edges(sheets);
  UnionFind components = edges.components();
  auto on_edge = [&](std::uint32_t a, std::uint32_t b) { return on_edge_of(edges, edges.find(edge_key(a, b))); };
  auto root = [&](std::uint32_t i) { return components.root(i); };
  using Corner = std::pair<std::uint32_t, std::uint32_t>;  // component, vertex
  std::map<Corner, std::vector<std::uint32_t>> free_at;    // the other ends of its free edges
  for (std::uint32_t n = 0; n < edges.size(); ++n) {
    const std::uint64_t key = edges.key(n);
    const OnEdge e = on_edge_of(edges, n);
    const auto a = static_cast<std::uint32_t>(key >> 32), b = static_cast<std::uint32_t>(key);
    if (e.count != 1 || others_on(a, b) != 0) continue;
    const std::uint32_t c = root(e.first);
    free_at[{c, a}].push_back(b);
    free_at[{c, b}].push_back(a);
  }
  for (auto& [corner, ends] : free_at) std::sort(ends.begin(), ends.end());
  // Only where two fans meet at a vertex does a free edge's direction matter (below).
  std::unordered_set<std::uint32_t> pinched;  // components
  for (const auto& [corner, ends] : free_at)
    if (ends.size() == 4) pinched.insert(corner.first);
  const std::vector<bool> flipped =
      pinched.empty() ? std::vector<bool>(sheets.size(), false)
                      : orientation(sheets, edges, [&](std::uint32_t t) { return pinched.count(root(t)) != 0; });

  // How the free edges at a vertex continue one another along a hole. Where a vertex is on two,
  // they join. Where two holes (or a hole and the rim) touch at a vertex, the sheet triangles
  // around it form two fans, each ending on two free edges, one going into the vertex and one out
  // of it (as the sheet is oriented): each hole is the gap between the fans, so a fan's incoming
  // edge continues the other fan's outgoing one. Anything else (more fans, a fan ending on an edge
  // that is not free) goes on nowhere: no hole passes there.
  auto third = [&](std::uint32_t t, std::uint32_t v, std::uint32_t a) {
    const IdTriangle& tri = sheets[t];
    return tri[0] != v && tri[0] != a ? tri[0] : tri[1] != v && tri[1] != a ? tri[1] : tri[2];
  };
  auto fan_end = [&](std::uint32_t v, std::uint32_t a) {  // across the fan at v from free edge (v, a)
    std::uint32_t t = on_edge(v, a).first, from = a;
    for (;;) {
      const std::uint32_t b = third(t, v, from);
      const OnEdge e = on_edge(v, b);
      if (e.count != 2) return e.count == 1 && others_on(v, b) == 0 ? b : kNoVertex;
      t = e.first == t ? e.second : e.first;
      from = b;
    }
  };
  auto into = [&](std::uint32_t v, std::uint32_t a) {  // whether free edge (v, a) goes a -> v
    const std::uint32_t t = on_edge(v, a).first;
    return traverses(sheets[t], a, v) != flipped[t];
  };
  std::map<std::pair<Corner, std::uint32_t>, std::uint32_t> onward;  // (corner, end) -> next end
  for (const auto& [corner, ends] : free_at) {
    if (ends.size() == 2) {
      onward[{corner, ends[0]}] = ends[1];
      onward[{corner, ends[1]}] = ends[0];
      continue;
    }
    if (ends.size() != 4) continue;
    const std::uint32_t v = corner.second, a = ends[0], b = fan_end(v, a);
    if (b == kNoVertex || into(v, a) == into(v, b)) continue;
    std::uint32_t c = kNoVertex, d = kNoVertex;  // the other fan's ends
    for (std::uint32_t w : ends)
      if (w != a && w != b) (c == kNoVertex ? c : d) = w;
    if (fan_end(v, c) != d || into(v, c) == into(v, d)) continue;
    const std::uint32_t a_mate = into(v, a) == into(v, c) ? d : c;  // the other fan's edge of the other way
    const std::uint32_t b_mate = a_mate == c ? d : c;
    onward[{corner, a}] = a_mate, onward[{corner, a_mate}] = a;
    onward[{corner, b}] = b_mate, onward[{corner, b_mate}] = b;
  }
  auto next = [&](const Corner& corner, std::uint32_t from) {
    const auto it = onward.find({corner, from});
    return it == onward.end() ? kNoVertex : it->second;
  };

  // The free edges in pieces, each a cycle or a path of them; a piece is a hole when it is a
  // cycle through distinct vertices and its component has a longer piece (the sheet's outer rim,
  // which stays).
  struct Piece {
    std::uint32_t component;
    std::vector<std::uint32_t> cycle;  // a hole's vertices in order, from its smallest
    std::size_t edges = 0;
    bool hole = false;
  };
  std::vector<Piece> pieces;
  std::unordered_set<std::uint64_t> traced;
  for (const auto& [corner, ends] : free_at)  // by increasing id in each component
    for (std::uint32_t first : ends) {
      if (!traced.insert(edge_key(corner.second, first)).second) continue;
      const std::uint32_t c = corner.first, start = corner.second;
      Piece piece{c, {start}, 1, false};
      // Forward from start through first until the piece closes or stops, then backward.
      std::uint32_t from = start, at = first;
      bool closed = false;
      for (;;) {
        const std::uint32_t to = next({c, at}, from);
        if (to == kNoVertex) break;
        if (!traced.insert(edge_key(at, to)).second) {
          closed = true;
          break;
        }
        piece.cycle.push_back(at);
        ++piece.edges;
        from = at, at = to;
      }
      if (closed) {
        std::vector<std::uint32_t> sorted = piece.cycle;
        std::sort(sorted.begin(), sorted.end());
        piece.hole = std::adjacent_find(sorted.begin(), sorted.end()) == sorted.end();
        if (piece.cycle[1] > piece.cycle.back()) std::reverse(piece.cycle.begin() + 1, piece.cycle.end());
      } else {
        for (from = first, at = start;;) {
          const std::uint32_t to = next({c, at}, from);
          if (to == kNoVertex || !traced.insert(edge_key(at, to)).second) break;
          ++piece.edges;
          from = at, at = to;
        }
      }
      pieces.push_back(std::move(piece));
    }
  std::unordered_map<std::uint32_t, std::size_t> longest;  // by component
  for (const Piece& p : pieces) longest[p.component] = std::max(longest[p.component], p.edges);
  if (continues)
    for (std::uint32_t n = 0; n < edges.size(); ++n) {
      const std::uint64_t key = edges.key(n);
      if (continues(static_cast<std::uint32_t>(key >> 32), static_cast<std::uint32_t>(key)))
        longest[root(edges.on[edges.start[n]])] = std::numeric_limits<std::size_t>::max();
    }
  std::vector<IdTriangle> out;
  std::unordered_set<std::uint64_t> filled_edges;  // of the holes filled so far: touching holes share vertices
  for (const Piece& p : pieces) {
    if (!p.hole || p.edges > max_edges || p.edges >= longest.at(p.component)) continue;
    auto is_edge = [&](std::uint32_t a, std::uint32_t b) {
      const std::uint32_t e = edges.find(edge_key(a, b));
      return (e != EdgeIndex::kNone && root(edges.on[edges.start[e]]) == p.component) || filled_edges.count(edge_key(a, b)) != 0;
    };
    const std::vector<IdTriangle> fill = triangulate(p.cycle, is_edge, position);
    for (const IdTriangle& t : fill)
      for (int k = 0; k < 3; ++k) filled_edges.insert(edge_key(t[k], t[(k + 1) % 3]));
    out.insert(out.end(), fill.begin(), fill.end());
  }
  return out;
}

}  // namespace convect::core
