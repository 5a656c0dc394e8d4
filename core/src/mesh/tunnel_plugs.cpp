#include "convect/core/tunnel_plugs.hpp"

#include <algorithm>
#include <unordered_map>
#include <unordered_set>

namespace convect::core {
namespace {

/// The surface's triangles around each vertex (ids up to the largest one used).
class Incidence {
 public:
  explicit Incidence(const std::vector<IdTriangle>& surface) : surface_(surface) {
    std::uint32_t n = 0;
    for (const IdTriangle& t : surface)
      for (std::uint32_t v : t) n = std::max(n, v + 1);
    start_.assign(std::size_t(n) + 1, 0);
    for (const IdTriangle& t : surface)
      for (std::uint32_t v : t) ++start_[v + 1];
    for (std::size_t v = 0; v < n; ++v) start_[v + 1] += start_[v];
    triangles_.resize(start_[n]);
    std::vector<std::uint32_t> fill(start_.begin(), start_.end() - 1);
    for (std::uint32_t i = 0; i < surface.size(); ++i)
      for (std::uint32_t v : surface[i]) triangles_[fill[v]++] = i;
  }

  /// The triangles with edge (a, b).
  std::vector<std::uint32_t> on_edge(std::uint32_t a, std::uint32_t b) const {
    std::vector<std::uint32_t> out;
    if (std::size_t(a) + 1 >= start_.size()) return out;
    for (std::uint32_t k = start_[a]; k < start_[a + 1]; ++k) {
      const IdTriangle& t = surface_[triangles_[k]];
      if (t[0] == b || t[1] == b || t[2] == b) out.push_back(triangles_[k]);
    }
    return out;
  }

  /// True when v's triangles form one closed fan: their edges opposite v, directed as the
  /// triangles go, make a single cycle.
  bool one_closed_fan(std::uint32_t v) const {
    if (std::size_t(v) + 1 >= start_.size() || start_[v] == start_[v + 1]) return false;
    std::unordered_map<std::uint32_t, std::uint32_t> next;  // the link: from -> to
    for (std::uint32_t k = start_[v]; k < start_[v + 1]; ++k) {
      const IdTriangle& t = surface_[triangles_[k]];
      const int c = t[0] == v ? 0 : t[1] == v ? 1 : 2;
      if (!next.emplace(t[(c + 1) % 3], t[(c + 2) % 3]).second) return false;  // a link vertex left twice
    }
    const std::uint32_t first = next.begin()->first;
    std::uint32_t at = first;
    for (std::size_t steps = 0; steps < next.size(); ++steps) {
      auto n = next.find(at);
      if (n == next.end()) return false;  // an open fan
      at = n->second;
      if (at == first) return steps + 1 == next.size();
    }
    return false;
  }

 private:
  const std::vector<IdTriangle>& surface_;
  std::vector<std::uint32_t> start_, triangles_;
};

bool is_edge_of(const IdTriangle& m, std::uint32_t a, std::uint32_t b) {
  for (int k = 0; k < 3; ++k)
    if ((m[k] == a && m[(k + 1) % 3] == b) || (m[k] == b && m[(k + 1) % 3] == a)) return true;
  return false;
}

/// True when a walk across the surface's two-triangle edges, not across m's edges nor the rims of
/// the plugs taken (`cut`), leads from `from` to `to` within kPlugSearchTriangles triangles.
bool joined_around(const Incidence& incidence, const std::vector<IdTriangle>& surface, const IdTriangle& m,
                   const std::unordered_set<std::uint64_t>& cut, std::uint32_t from, std::uint32_t to) {
  std::vector<std::uint32_t> queue{from};
  std::unordered_set<std::uint32_t> seen{from};
  for (std::size_t q = 0; q < queue.size() && queue.size() < kPlugSearchTriangles; ++q) {
    const IdTriangle& t = surface[queue[q]];
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t a = t[k], b = t[(k + 1) % 3];
      if (is_edge_of(m, a, b) || cut.count(edge_key(a, b))) continue;
      const std::vector<std::uint32_t> across = incidence.on_edge(a, b);
      if (across.size() != 2) continue;
      const std::uint32_t other = across[0] == queue[q] ? across[1] : across[0];
      if (other == to) return true;
      if (seen.insert(other).second) queue.push_back(other);
    }
  }
  return false;
}

}  // namespace

std::vector<std::uint32_t> tunnel_plugs(const std::vector<IdTriangle>& thin, const std::vector<bool>& kept,
                                        const std::vector<IdTriangle>& surface,
                                        const SurfaceOnEdges& on_thin_edges) {
  // The result's other triangles are the surface and the kept sheets. Candidates first: dropped
  // thin facets with each edge on exactly two of them.
  std::vector<IdTriangle> sheets;
  std::unordered_map<std::uint64_t, std::uint32_t> on_sheets;
  for (std::uint32_t i = 0; i < thin.size(); ++i) {
    if (!kept[i]) continue;
    sheets.push_back(thin[i]);
    for (int k = 0; k < 3; ++k) ++on_sheets[edge_key(thin[i][k], thin[i][(k + 1) % 3])];
  }
  auto others_on = [&](std::uint64_t e) {
    auto s = on_sheets.find(e);
    return on_thin_edges.counts.at(on_thin_edges.find(e)) + (s == on_sheets.end() ? 0 : s->second);
  };
  std::vector<std::uint32_t> candidates;
  for (std::uint32_t i = 0; i < thin.size(); ++i) {
    if (kept[i]) continue;
    bool two_each = true;
    for (int k = 0; k < 3; ++k) two_each = two_each && others_on(edge_key(thin[i][k], thin[i][(k + 1) % 3])) == 2;
    if (two_each) candidates.push_back(i);
  }
  std::vector<std::uint32_t> plugs;
  if (candidates.empty()) return plugs;
  // One at a time, in the order of their sorted ids (whatever order the facets come in), each
  // against the surface the plugs taken before leave: cut along their rims (two plugs on one
  // tunnel would cut a shell off it), and with two fans at their vertices (a candidate on one is
  // left).
  std::sort(candidates.begin(), candidates.end(),
            [&](std::uint32_t a, std::uint32_t b) { return sorted_ids(thin[a]) < sorted_ids(thin[b]); });
  std::vector<IdTriangle> others(surface);
  others.insert(others.end(), sheets.begin(), sheets.end());
  const Incidence incidence(others);
  std::unordered_set<std::uint32_t> plugged;  // the vertices of the plugs taken
  std::unordered_set<std::uint64_t> cut;       // their edges
  for (std::uint32_t i : candidates) {
    const IdTriangle& m = thin[i];
    if (plugged.count(m[0]) || plugged.count(m[1]) || plugged.count(m[2])) continue;
    if (!incidence.one_closed_fan(m[0]) || !incidence.one_closed_fan(m[1]) || !incidence.one_closed_fan(m[2])) continue;
    const std::vector<std::uint32_t> sides = incidence.on_edge(m[0], m[1]);
    if (sides.size() != 2 || !joined_around(incidence, others, m, cut, sides[0], sides[1])) continue;
    plugs.push_back(i);
    plugged.insert(m.begin(), m.end());
    for (int k = 0; k < 3; ++k) cut.insert(edge_key(m[k], m[(k + 1) % 3]));
  }
  return plugs;
}

}  // namespace convect::core
