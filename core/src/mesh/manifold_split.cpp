#include "convect/core/manifold_split.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <string>
#include <tuple>
#include <unordered_map>
#include <vector>

#include "convect/core/error.hpp"

namespace convect::core {
namespace {

/// A triangle's use of an undirected edge lo < hi, in the bucket of lo: hi in the high 32 bits,
/// then the side (3 * triangle + k: from corner k to the next) and whether it traverses lo -> hi
/// (so that a bucket sorts by hi as integers, then by triangle).
using EdgeUse = std::uint64_t;
std::uint32_t high_end(EdgeUse u) { return static_cast<std::uint32_t>(u >> 32); }
std::uint32_t side_of(EdgeUse u) { return static_cast<std::uint32_t>(u) >> 1; }
std::uint32_t triangle_of(EdgeUse u) { return side_of(u) / 3; }
bool forward(EdgeUse u) { return (u & 1) != 0; }
/// The corner where side s ends (the next one of its triangle).
std::uint32_t side_end(std::uint32_t s) { return s % 3 == 2 ? s - 2 : s + 1; }
/// The corners of a use at its edge's lower and higher ends, without reading its triangle (1M
/// triceratops scan: the split 0.51 -> 0.43 s on a warm heap).
std::uint32_t lower_corner(EdgeUse u) { return forward(u) ? side_of(u) : side_end(side_of(u)); }
std::uint32_t higher_corner(EdgeUse u) { return forward(u) ? side_end(side_of(u)) : side_of(u); }

std::uint32_t third_vertex(const Triangle& t, std::uint32_t lo, std::uint32_t hi) {
  for (std::uint32_t v : t)
    if (v != lo && v != hi) return v;
  return lo;
}

/// An edge of three or more triangles: its ends, its first use, its triangles around it (in the
/// order of their uses: ascending triangle) and the pairs that continue each other.
struct Shared {
  std::uint32_t lo, hi;
  std::size_t first;
  std::vector<EdgeTriangle> around;
  std::vector<std::uint32_t> triangles;  // of each use
  std::vector<std::pair<std::size_t, std::size_t>> pairs;
};

/// An edge of three or more triangles is tangled when its pairs leave more than two of its
/// triangles between the same fans of its ends: fan(t, v) names the fan of triangle t at vertex v.
template <class Fan>
bool tangled(const Shared& e, const Fan& fan) {
  std::vector<std::pair<std::uint64_t, std::uint64_t>> ends;
  for (std::uint32_t t : e.triangles) ends.emplace_back(fan(t, e.lo), fan(t, e.hi));
  return passes_more_than_twice(std::move(ends));
}

/// The fans at vertex x of its triangles `star` (ascending), joined across each edge at x: a
/// shared edge by its pairs (`pairs_of`: by its index in `shared`), another by its two triangles
/// when they traverse it in opposite directions. fan[k] is the fan of star[k].
template <class PairsOf>
std::vector<std::uint32_t> fans_around(const Mesh& m, std::uint32_t x, const std::vector<std::uint32_t>& star,
                                       const std::unordered_map<std::uint64_t, std::size_t>& shared_at,
                                       const PairsOf& pairs_of) {
  std::vector<std::uint32_t> fan(star.size());
  std::iota(fan.begin(), fan.end(), 0u);
  auto find = [&](std::uint32_t k) {
    while (fan[k] != k) k = fan[k] = fan[fan[k]];
    return k;
  };
  struct Use {
    std::uint32_t other, k;
    bool forward;
    bool operator<(const Use& u) const { return std::tie(other, k) < std::tie(u.other, u.k); }
  };
  std::vector<Use> uses;
  for (std::uint32_t k = 0; k < star.size(); ++k) {
    const Triangle& t = m.triangles[star[k]];
    for (int c = 0; c < 3; ++c) {
      const std::uint32_t a = t[c], b = t[(c + 1) % 3];
      if (a == b || (a != x && b != x)) continue;
      const std::uint32_t w = a == x ? b : a;
      uses.push_back({w, k, a < b});  // forward: from the lower end to the higher
    }
  }
  std::sort(uses.begin(), uses.end());
  for (std::size_t i = 0, j; i < uses.size(); i = j) {
    for (j = i; j < uses.size() && uses[j].other == uses[i].other; ++j) {}
    const std::uint32_t w = uses[i].other;
    auto e = shared_at.find((std::uint64_t(std::min(x, w)) << 32) | std::max(x, w));
    if (e != shared_at.end()) {
      for (const auto& [p, q] : pairs_of(e->second)) fan[find(uses[i + p].k)] = find(uses[i + q].k);
    } else if (j - i == 2 && uses[i].forward != uses[i + 1].forward) {
      fan[find(uses[i].k)] = find(uses[i + 1].k);
    }
  }
  for (std::uint32_t k = 0; k < star.size(); ++k) fan[k] = find(k);
  return fan;
}

/// A tangled edge's fans hold its sheets in a way no pinch describes (a fan at one end passes the
/// edge three times, say). Each tangled edge of at most kMaxUntangledTriangles triangles takes,
/// among the pairings of its triangles that keep the orientation (orientable_pairings), the first
/// under which fewer of the shared edges at its ends are tangled, the fans at its ends recomputed
/// (fans_around; `fan` gives the current fans elsewhere). Returns how many edges changed pairs.
template <class Fan>
std::uint64_t untangle(const Mesh& m, std::vector<Shared>& shared, const Fan& fan) {
  std::vector<std::size_t> knots;
  for (std::size_t i = 0; i < shared.size(); ++i)
    if (shared[i].around.size() <= kMaxUntangledTriangles && tangled(shared[i], fan)) knots.push_back(i);
  if (knots.empty()) return 0;
  std::unordered_map<std::uint64_t, std::size_t> shared_at;
  for (std::size_t i = 0; i < shared.size(); ++i) shared_at[(std::uint64_t(shared[i].lo) << 32) | shared[i].hi] = i;
  std::unordered_map<std::uint32_t, std::vector<std::uint32_t>> star;
  for (std::size_t i : knots) star[shared[i].lo], star[shared[i].hi];
  for (std::uint32_t t = 0; t < m.triangles.size(); ++t)
    for (std::uint32_t v : m.triangles[t]) {
      auto s = star.find(v);
      if (s != star.end() && (s->second.empty() || s->second.back() != t)) s->second.push_back(t);
    }
  std::uint64_t changed = 0;
  for (std::size_t knot : knots) {
    Shared& e = shared[knot];
    const std::vector<std::uint32_t>& at_lo = star[e.lo];
    const std::vector<std::uint32_t>& at_hi = star[e.hi];
    // The shared edges at either end.
    std::vector<std::size_t> near;
    for (std::uint32_t x : {e.lo, e.hi})
      for (std::uint32_t t : star[x])
        for (std::uint32_t w : m.triangles[t]) {
          auto s = shared_at.find((std::uint64_t(std::min(x, w)) << 32) | std::max(x, w));
          if (w != x && s != shared_at.end()) near.push_back(s->second);
        }
    std::sort(near.begin(), near.end());
    near.erase(std::unique(near.begin(), near.end()), near.end());
    auto count = [&](const std::vector<std::pair<std::size_t, std::size_t>>& pairs) {
      auto pairs_of = [&](std::size_t i) -> const std::vector<std::pair<std::size_t, std::size_t>>& {
        return i == knot ? pairs : shared[i].pairs;
      };
      const std::vector<std::uint32_t> lo_fans = fans_around(m, e.lo, at_lo, shared_at, pairs_of);
      const std::vector<std::uint32_t> hi_fans = fans_around(m, e.hi, at_hi, shared_at, pairs_of);
      auto local = [&](std::uint32_t t, std::uint32_t v) {
        auto in = [&](const std::vector<std::uint32_t>& s, const std::vector<std::uint32_t>& fans) {
          return fans[std::lower_bound(s.begin(), s.end(), t) - s.begin()];
        };
        // Fans of one end and of the other are numbered apart, and apart from `fan`'s.
        return v == e.lo ? in(at_lo, lo_fans) : v == e.hi ? in(at_hi, hi_fans) : fan(t, v);
      };
      std::size_t n = 0;
      for (std::size_t i : near) n += tangled(shared[i], local);
      return n;
    };
    std::size_t best = count(e.pairs);
    std::vector<std::pair<std::size_t, std::size_t>> chosen = e.pairs;
    for (const auto& pairs : orientable_pairings(m.vertices[e.lo], m.vertices[e.hi], e.around)) {
      const std::size_t n = count(pairs);
      if (n < best) best = n, chosen = pairs;
    }
    if (chosen != e.pairs) {
      e.pairs = chosen;
      ++changed;
    }
  }
  return changed;
}

/// pinch_pairs on the uses `group` of an edge (its pairs stay inside it: a pair joins two uses of
/// one fan): whether it changes them, and the group's new pairs, as indices into `around`.
std::pair<bool, std::vector<std::pair<std::size_t, std::size_t>>> restricted_pinch(
    const std::vector<EdgeTriangle>& around, const std::vector<std::pair<std::size_t, std::size_t>>& pairs,
    const std::vector<std::size_t>& group) {
  std::vector<EdgeTriangle> sub;
  for (std::size_t k : group) sub.push_back(around[k]);
  auto local = [&](std::size_t k) { return static_cast<std::size_t>(std::find(group.begin(), group.end(), k) - group.begin()); };
  std::vector<std::pair<std::size_t, std::size_t>> sub_pairs;
  for (const auto& [x, y] : pairs)
    if (local(x) < group.size() && local(y) < group.size()) sub_pairs.emplace_back(local(x), local(y));
  const auto repaired = pinch_pairs(sub, sub_pairs);
  std::vector<std::pair<std::size_t, std::size_t>> out;
  for (const auto& [x, y] : repaired) out.emplace_back(group[x], group[y]);
  return {repaired != sub_pairs, out};
}

/// An edge seen from its lesser end (by coordinates): `flip` when that is `b`, and the indices of
/// `around` ranked by apex, then by direction from that end. Neither the order of `around` nor
/// which end is called `a` changes it, so both ends of an edge (the streaming writer asks each)
/// compute alike from it (continuing_pairs, orientable_pairings).
struct FromLesserEnd {
  bool flip;
  std::vector<std::size_t> rank;
};
FromLesserEnd from_lesser_end(const Vec3& a, const Vec3& b, const std::vector<EdgeTriangle>& around) {
  FromLesserEnd e{std::tie(b.x, b.y, b.z) < std::tie(a.x, a.y, a.z), std::vector<std::size_t>(around.size())};
  std::iota(e.rank.begin(), e.rank.end(), 0);
  std::sort(e.rank.begin(), e.rank.end(), [&](std::size_t x, std::size_t y) {
    const Vec3 &p = around[x].apex, &q = around[y].apex;
    return std::make_tuple(p.x, p.y, p.z, around[x].forward != e.flip) <
           std::make_tuple(q.x, q.y, q.z, around[y].forward != e.flip);
  });
  return e;
}

}  // namespace

std::vector<std::vector<std::pair<std::size_t, std::size_t>>> orientable_pairings(const Vec3& a, const Vec3& b,
                                                                                  const std::vector<EdgeTriangle>& around) {
  // Enumerated over the triangles ranked by apex (then direction from the lesser end), and the
  // smaller direction matched into the larger (on a tie, the direction of the first ranked), so
  // that the order of `around` and the naming of the edge's ends do not change which pairing
  // comes first.
  const std::vector<std::size_t> rank = from_lesser_end(a, b, around).rank;
  std::vector<std::size_t> one, other;  // positions in `rank`, ascending
  for (std::size_t r = 0; r < rank.size(); ++r)
    (around[rank[r]].forward == around[rank[0]].forward ? one : other).push_back(r);
  const bool one_is_few = one.size() <= other.size();
  const std::vector<std::size_t>& few = one_is_few ? one : other;
  std::vector<std::size_t> many = one_is_few ? other : one;
  std::vector<std::vector<std::pair<std::size_t, std::size_t>>> out;
  do {
    std::vector<std::pair<std::size_t, std::size_t>> pairs;
    for (std::size_t i = 0; i < few.size(); ++i) {
      const std::size_t x = rank[few[i]], y = rank[many[i]];
      pairs.emplace_back(around[x].forward ? y : x, around[x].forward ? x : y);  // (backward, forward)
    }
    std::sort(pairs.begin(), pairs.end());
    if (std::find(out.begin(), out.end(), pairs) == out.end()) out.push_back(pairs);
  } while (std::next_permutation(many.begin(), many.end()));
  return out;
}

bool passes_more_than_twice(std::vector<std::pair<std::uint64_t, std::uint64_t>> ends) {
  std::sort(ends.begin(), ends.end());
  for (std::size_t a = 0; a + 2 < ends.size(); ++a)
    if (ends[a] == ends[a + 2]) return true;
  return false;
}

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
  // The arithmetic is the same whichever end is `a` and whatever the order of `around`: the axis
  // runs from the lesser end and the angles start at the first ranked apex (from_lesser_end).
  // Sheets folded flat on each other tie in angle up to rounding, and the two ends of the edge
  // must still pair the triangles alike.
  const auto [flip, rank] = from_lesser_end(a, b, around);
  const Vec3& from = flip ? b : a;
  auto ahead = [&, flip = flip](std::size_t k) { return around[k].forward != flip; };  // traverses from -> to
  const Vec3 axis = sub(flip ? a : b, from);
  const double axis2 = dot(axis, axis);
  auto perpendicular = [&](const Vec3& apex) {
    const Vec3 w = sub(apex, from);
    const double s = dot(w, axis) / axis2;
    return Vec3{w.x - s * axis.x, w.y - s * axis.y, w.z - s * axis.z};
  };
  const Vec3 e1 = perpendicular(around[rank[0]].apex), e2 = cross(axis, e1);
  std::vector<std::tuple<double, bool, std::size_t>> order;
  for (std::size_t r = 0; r < rank.size(); ++r) {
    const Vec3 w = perpendicular(around[rank[r]].apex);
    order.emplace_back(std::atan2(dot(w, e2), dot(w, e1)), ahead(rank[r]), r);
  }
  std::sort(order.begin(), order.end());
  for (std::size_t k = 0; k < order.size(); ++k) {
    const std::size_t here = rank[std::get<2>(order[k])], next = rank[std::get<2>(order[(k + 1) % order.size()])];
    if (!ahead(here) && ahead(next)) flip ? pairs.emplace_back(next, here) : pairs.emplace_back(here, next);
  }
  std::sort(pairs.begin(), pairs.end());
  // A tunnel plug (tunnel_plugs.hpp) written on both sides: two of the four triangles coincide,
  // opposite. Ordered backward first (the tie above), the rule pairs them with each other, which
  // would part the plug from the surface; each is paired instead with the triangle its side faces,
  // which closes the tunnel on both sides.
  if (around.size() == 4 && pairs.size() == 2) {
    for (std::size_t i = 0; i < 4; ++i)
      for (std::size_t j = i + 1; j < 4; ++j)
        if (around[i].forward != around[j].forward && around[i].apex.x == around[j].apex.x &&
            around[i].apex.y == around[j].apex.y && around[i].apex.z == around[j].apex.z)
          return pinch_pairs(around, pairs);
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

std::vector<std::vector<std::size_t>> pinch_candidates(const std::vector<EdgeTriangle>& around,
                                                       const std::vector<std::pair<std::size_t, std::size_t>>& pairs,
                                                       const std::vector<std::uint32_t>& fan) {
  std::vector<std::vector<std::size_t>> out;
  std::vector<bool> done(around.size(), false);
  for (std::size_t k = 0; k < around.size(); ++k) {
    if (done[k]) continue;
    std::vector<std::size_t> group;
    for (std::size_t j = k; j < around.size(); ++j)
      if (fan[j] == fan[k]) group.push_back(j), done[j] = true;
    if (group.size() != 3 && group.size() != 4) continue;
    if (restricted_pinch(around, pairs, group).first) out.push_back(group);
  }
  return out;
}

std::vector<std::pair<std::size_t, std::size_t>> pinched_pairs(const std::vector<EdgeTriangle>& around,
                                                              const std::vector<std::pair<std::size_t, std::size_t>>& pairs,
                                                              const std::vector<std::vector<std::size_t>>& pinched) {
  std::vector<std::pair<std::size_t, std::size_t>> out;
  std::vector<bool> in_pinched(around.size(), false);
  for (const auto& group : pinched) {
    for (std::size_t k : group) in_pinched[k] = true;
    const auto repaired = restricted_pinch(around, pairs, group).second;
    out.insert(out.end(), repaired.begin(), repaired.end());
  }
  for (const auto& p : pairs)
    if (!in_pinched[p.first]) out.push_back(p);
  return out;
}

SplitCounts split_non_manifold(Mesh& m) {
  SplitCounts counts;
  // An edge use packs 2 * side + 1 in 32 bits, a side (and a corner) being 3 * triangle + k.
  constexpr std::size_t kMaxTriangles = 0x7FFFFFFFu / 3;
  if (m.triangles.size() > kMaxTriangles)
    throw InvalidInput("the manifold split takes at most " + std::to_string(kMaxTriangles) + " triangles, not " +
                       std::to_string(m.triangles.size()));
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
        if (a != b) uses[fill[std::min(a, b)]++] = (EdgeUse(std::max(a, b)) << 32) | (EdgeUse(3 * i + k) << 1) | (a < b);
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
  auto join = [&](EdgeUse x, EdgeUse y) {
    parent[find(lower_corner(x))] = find(lower_corner(y));
    parent[find(higher_corner(x))] = find(higher_corner(y));
  };
  // The edges of three or more triangles, paired by continuing_pairs.
  std::vector<Shared> shared;
  // Joins across every edge; the first time, also finds the edges of three or more triangles.
  auto join_all = [&](bool first_time) {
    std::iota(parent.begin(), parent.end(), 0u);
    for (std::uint32_t lo = 0; lo < n; ++lo)
      for (std::size_t i = start[lo], j; i < start[lo + 1]; i = j) {
        j = edge_end(lo, i);
        // Nearly every edge: continuing_pairs' answer without its geometry.
        if (j - i == 2 && forward(uses[i]) != forward(uses[i + 1])) join(uses[i], uses[i + 1]);
        if (j - i <= 2 || !first_time) continue;
        const std::uint32_t hi = high_end(uses[i]);
        Shared e{lo, hi, i, {}, {}, {}};
        for (std::size_t k = i; k < j; ++k) {
          e.around.push_back({forward(uses[k]), m.vertices[third_vertex(m.triangles[triangle_of(uses[k])], lo, hi)]});
          e.triangles.push_back(triangle_of(uses[k]));
        }
        e.pairs = continuing_pairs(m.vertices[lo], m.vertices[hi], e.around);
        shared.push_back(std::move(e));
      }
    for (const Shared& e : shared)
      for (const auto& [x, y] : e.pairs) join(uses[e.first + x], uses[e.first + y]);
  };
  join_all(true);
  counts.paired_edges = shared.size();
  // A pinched edge: the triangles of one fan at each end are the same 3 or 4 (a tube squeezed to
  // the edge); pinch_pairs cuts those fans, and the corners are joined again.
  auto fans_at = [&](const Shared& e, std::uint32_t v) {
    std::vector<std::uint32_t> fan;
    for (std::size_t k = 0; k < e.around.size(); ++k) fan.push_back(find(corner(triangle_of(uses[e.first + k]), v)));
    return fan;
  };
  for (Shared& e : shared) {
    const auto at_lo = pinch_candidates(e.around, e.pairs, fans_at(e, e.lo));
    if (at_lo.empty()) continue;
    const auto at_hi = pinch_candidates(e.around, e.pairs, fans_at(e, high_end(uses[e.first])));
    std::vector<std::vector<std::size_t>> both;
    for (const auto& group : at_lo)
      if (std::find(at_hi.begin(), at_hi.end(), group) != at_hi.end()) both.push_back(group);
    if (both.empty()) continue;
    e.pairs = pinched_pairs(e.around, e.pairs, both);
    counts.pinched_edges += both.size();  // groups: an edge may hold two squeezed tubes
  }
  if (counts.pinched_edges > 0) join_all(false);
  counts.untangled_edges = untangle(m, shared, [&](std::uint32_t t, std::uint32_t v) { return find(corner(t, v)); });
  if (counts.untangled_edges > 0) join_all(false);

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
