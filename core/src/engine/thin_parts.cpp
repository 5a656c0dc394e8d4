#include "convect/core/thin_parts.hpp"

#include <algorithm>
#include <cmath>
#include <queue>

#include "convect/core/delaunay.hpp"
#include "convect/core/key_sort.hpp"
#include "convect/core/union_find.hpp"

namespace convect::core {
namespace {

bool attaches(const IdTriangle& t, const EdgeTest& attached) {
  return attached(t[0], t[1]) || attached(t[1], t[2]) || attached(t[2], t[0]);
}

}  // namespace

std::vector<std::uint32_t> order_by_sorted_ids(const std::vector<IdTriangle>& triangles) {
  std::vector<std::uint64_t> keys(triangles.size());
  for (std::size_t i = 0; i < triangles.size(); ++i) keys[i] = sorted_ids(triangles[i])[2];
  const std::vector<std::uint32_t> by_largest = sort_keys(keys);
  for (std::size_t p = 0; p < triangles.size(); ++p) {
    const IdTriangle s = sorted_ids(triangles[by_largest[p]]);
    keys[p] = std::uint64_t(s[0]) << 32 | s[1];
  }
  std::vector<std::uint32_t> order = sort_keys(keys);
  for (std::uint32_t& i : order) i = by_largest[i];
  return order;
}

bool opens_across(const std::array<Vec3, 3>& t, int k) {
  auto point = [](const Vec3& p) { return Point(p.x, p.y, p.z); };
  return CGAL::angle(point(t[k]), point(t[(k + 2) % 3]), point(t[(k + 1) % 3])) == CGAL::OBTUSE;
}

EdgeIndex::EdgeIndex(std::size_t expected) {
  capacity_ = 16;
  shift_ = 60;
  while (capacity_ < 2 * expected) capacity_ *= 2, --shift_;
  slots_.reset(static_cast<Slot*>(std::calloc(capacity_, sizeof(Slot))));
  if (!slots_) throw std::bad_alloc();
  keys_.reserve(expected);
}

std::uint32_t EdgeIndex::insert(std::uint64_t key) {
  if (2 * (keys_.size() + 1) > capacity_) {  // grow: rehash at twice the room
    EdgeIndex bigger(2 * keys_.size() + 2);
    for (std::uint64_t k : keys_) bigger.insert(k);
    *this = std::move(bigger);
  }
  const std::size_t mask = capacity_ - 1;
  for (std::size_t s = slot(key);; s = (s + 1) & mask) {
    Slot& at = slots_[s];
    if (at.key == key) return at.number;
    if (at.key == 0) {
      at.key = key;
      at.number = static_cast<std::uint32_t>(keys_.size());
      keys_.push_back(key);
      return at.number;
    }
  }
}

std::uint32_t EdgeIndex::find(std::uint64_t key) const {
  const std::size_t mask = capacity_ - 1;
  for (std::size_t s = slot(key);; s = (s + 1) & mask) {
    const Slot& at = slots_[s];
    if (at.key == key) return at.number;
    if (at.key == 0) return kNone;
  }
}

namespace {

/// The place of `key` in the increasing `keys`, or EdgeIndex::kNone.
std::uint32_t place(const std::vector<std::uint64_t>& keys, std::uint64_t key) {
  const auto at = std::lower_bound(keys.begin(), keys.end(), key);
  return at != keys.end() && *at == key ? static_cast<std::uint32_t>(at - keys.begin()) : EdgeIndex::kNone;
}

}  // namespace

std::uint32_t SurfaceOnEdges::find(std::uint64_t key) const { return place(keys, key); }

SurfaceOnEdges surface_on_edges(const std::vector<IdTriangle>& facets, const std::vector<IdTriangle>& surface) {
  // A surface triangle's edge is looked up only when both its ends are facet vertices: marked in
  // a bit set, they spare the lookups of nearly every edge of a clean scan.
  SurfaceOnEdges out;
  out.keys.reserve(3 * facets.size());
  std::vector<bool> marked;
  for (const IdTriangle& t : facets)
    for (int k = 0; k < 3; ++k) {
      out.keys.push_back(edge_key(t[k], t[(k + 1) % 3]));
      if (t[k] >= marked.size()) marked.resize(std::size_t(t[k]) + 1, false);
      marked[t[k]] = true;
    }
  sort_keys(out.keys);
  out.keys.erase(std::unique(out.keys.begin(), out.keys.end()), out.keys.end());
  out.keys.shrink_to_fit();
  out.counts.assign(out.keys.size(), 0);
  auto is_marked = [&](std::uint32_t v) { return v < marked.size() && marked[v]; };
  for (const IdTriangle& t : surface)
    for (int k = 0; k < 3; ++k) {
      if (!is_marked(t[k]) || !is_marked(t[(k + 1) % 3])) continue;
      const std::uint32_t e = out.find(edge_key(t[k], t[(k + 1) % 3]));
      if (e != EdgeIndex::kNone) ++out.counts[e];
    }
  return out;
}

TriangleEdges::TriangleEdges(const std::vector<IdTriangle>& triangles) : edge_of(3 * triangles.size()) {
  // The triangles' sides sorted by key: each run of one key is an edge, and lists its triangles
  // in increasing order (the sort is stable).
  std::vector<std::uint64_t> sides;
  sides.reserve(3 * triangles.size());
  for (const IdTriangle& t : triangles)
    for (int k = 0; k < 3; ++k) sides.push_back(edge_key(t[k], t[(k + 1) % 3]));
  const std::vector<std::uint32_t> order = sort_keys(sides);
  on.resize(sides.size());
  for (std::size_t p = 0; p < sides.size(); ++p) {
    if (p == 0 || sides[p] != sides[p - 1]) {
      keys.push_back(sides[p]);
      start.push_back(static_cast<std::uint32_t>(p));
    }
    edge_of[order[p]] = static_cast<std::uint32_t>(keys.size() - 1);
    on[p] = order[p] / 3;
  }
  start.push_back(static_cast<std::uint32_t>(sides.size()));
}

std::uint32_t TriangleEdges::find(std::uint64_t key) const { return place(keys, key); }

std::vector<std::uint32_t> TriangleEdges::across() const {
  std::vector<std::uint32_t> out(edge_of.size(), kNone);
  for (std::uint32_t e = 0; e < size(); ++e) {
    if (count(e) != 2) continue;
    const std::uint32_t t = on[start[e]], u = on[start[e] + 1];
    // Their sides on e (two of one triangle where it has the edge twice).
    std::uint32_t side_t = 3 * t, side_u = 3 * u;
    while (edge_of[side_t] != e) ++side_t;
    if (u == t) side_u = side_t + 1;
    while (edge_of[side_u] != e) ++side_u;
    out[side_t] = u;
    out[side_u] = t;
  }
  return out;
}

UnionFind TriangleEdges::components() const {
  const auto n = static_cast<std::uint32_t>(edge_of.size() / 3);
  UnionFind out(n);
  for (std::uint32_t i = 0; i < n; ++i)
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t first = on[start[edge_of[3 * i + k]]];
      if (first != i) out.join(i, first);
    }
  return out;
}

PerEdge count_on_edges(const TriangleEdges& edges, const std::function<std::uint32_t(std::uint32_t, std::uint32_t)>& on) {
  PerEdge counts(edges.size());
  for (std::uint32_t e = 0; e < edges.size(); ++e) {
    const auto [a, b] = edges.ends(e);
    counts[e] = on(a, b);
  }
  return counts;
}

std::vector<bool> surviving_thin_facets(const std::vector<IdTriangle>& thin, const std::vector<IdTriangle>& surface,
                                        const std::function<Vec3(std::uint32_t)>& position) {
  const SurfaceOnEdges on_thin_edges = surface_on_edges(thin, surface);
  const TriangleEdges edges(thin);
  return surviving_thin_facets(
      thin, edges, count_on_edges(edges, [&](std::uint32_t a, std::uint32_t b) { return on_thin_edges.at(a, b); }),
      position);
}

std::vector<bool> surviving_thin_facets(const std::vector<IdTriangle>& thin, const TriangleEdges& edges,
                                        const PerEdge& surface_on, const std::function<Vec3(std::uint32_t)>& position) {
  // For each edge of the thin facets, how many facets are left on it, and which thin ones (a list
  // per edge, in one array).
  const std::vector<std::uint32_t>& edge_of = edges.edge_of;
  const std::vector<std::uint32_t>& start = edges.start;
  const std::vector<std::uint32_t>& on = edges.on;
  const std::size_t n = edges.size();
  std::vector<std::uint32_t> left(n, 0);
  for (std::uint32_t e = 0; e < n; ++e) left[e] = edges.count(e) + surface_on[e];
  std::vector<bool> kept(thin.size(), true);
  auto corners = [&](std::uint32_t i) {
    return std::array<Vec3, 3>{position(thin[i][0]), position(thin[i][1]), position(thin[i][2])};
  };
  // Edges that have only one thin facet left, to test it across them.
  std::vector<std::uint32_t> free_edges;
  for (std::uint32_t e = 0; e < n; ++e)
    if (left[e] == 1 && start[e + 1] - start[e] == 1) free_edges.push_back(e);
  while (!free_edges.empty()) {
    const std::uint32_t e = free_edges.back();
    free_edges.pop_back();
    std::uint32_t facet = 0;
    bool found = false;
    for (std::uint32_t k = start[e]; k < start[e + 1]; ++k)
      if (kept[on[k]]) facet = on[k], found = true;
    if (left[e] != 1 || !found) continue;  // the last one is a surface facet
    int k = 0;
    while (edge_of[3 * facet + k] != e) ++k;
    if (!opens_across(corners(facet), k)) continue;
    kept[facet] = false;
    for (int j = 0; j < 3; ++j)
      if (--left[edge_of[3 * facet + j]] == 1) free_edges.push_back(edge_of[3 * facet + j]);
  }
  return kept;
}

void keep_large_sheets(const std::vector<IdTriangle>& thin, const TriangleEdges& edges, std::vector<bool>& kept,
                       std::size_t min_triangles, const EdgeTest& attached) {
  if (min_triangles <= 1) return;
  UnionFind sheets(thin.size());
  std::vector<std::uint32_t> first_on(edges.size(), EdgeIndex::kNone);  // by edge: its first kept facet
  for (std::uint32_t i = 0; i < thin.size(); ++i)
    for (int k = 0; k < 3 && kept[i]; ++k) {
      std::uint32_t& first = first_on[edges.edge_of[3 * i + k]];
      if (first == EdgeIndex::kNone) {
        first = i;
      } else {
        sheets.join(i, first);
      }
    }
  std::vector<std::size_t> size(thin.size(), 0);
  for (std::uint32_t i = 0; i < thin.size(); ++i) size[sheets.root(i)] += kept[i];
  if (attached)
    for (std::uint32_t i = 0; i < thin.size(); ++i)
      if (kept[i] && attaches(thin[i], attached)) size[sheets.root(i)] = min_triangles;
  for (std::uint32_t i = 0; i < thin.size(); ++i) kept[i] = kept[i] && size[sheets.root(i)] >= min_triangles;
}

std::size_t drop_sheet_fins(const std::vector<IdTriangle>& thin, const TriangleEdges& edges, std::vector<bool>& kept,
                            const PerEdge& others, std::size_t min_triangles, const EdgeTest& attached) {
  if (min_triangles <= 1) return 0;
  const std::vector<std::uint32_t>& edge_of = edges.edge_of;
  // By edge: the kept facets on it and the first of them (`others`: the other triangles of the result).
  std::vector<std::uint32_t> uses(edges.size(), 0), first(edges.size(), EdgeIndex::kNone);
  for (std::uint32_t i = 0; i < thin.size(); ++i)
    for (int k = 0; k < 3 && kept[i]; ++k) {
      const std::uint32_t e = edge_of[3 * i + k];
      if (uses[e]++ == 0) first[e] = i;
    }
  UnionFind pieces(thin.size());
  for (std::uint32_t i = 0; i < thin.size(); ++i)
    for (int k = 0; k < 3 && kept[i]; ++k) {
      const std::uint32_t e = edge_of[3 * i + k];
      if (uses[e] == 2 && first[e] != i && others[e] == 0) pieces.join(i, first[e]);
    }
  // An edge along which a piece meets the rest: neither free nor joining two of its facets.
  auto meeting = [&](std::uint32_t i, std::uint32_t e) {
    return others[e] != 0 || uses[e] > 2 || (uses[e] == 2 && pieces.root(first[e]) != pieces.root(i));
  };
  std::vector<std::uint32_t> size(thin.size(), 0);
  std::vector<bool> meets(thin.size(), false);
  for (std::uint32_t i = 0; i < thin.size(); ++i) {
    if (!kept[i]) continue;
    const std::uint32_t r = pieces.root(i);
    ++size[r];
    for (int k = 0; k < 3; ++k) meets[r] = meets[r] || meeting(i, edge_of[3 * i + k]);
  }
  if (attached)
    for (std::uint32_t i = 0; i < thin.size(); ++i)
      if (kept[i] && attaches(thin[i], attached)) size[pieces.root(i)] = static_cast<std::uint32_t>(min_triangles);
  // The candidates one at a time, in the order of their least facet by sorted ids (an order of
  // the facets alone, so that the stream, which decides sheets apart, drops the same): one goes
  // when every edge it meets the rest along keeps two triangles or more without it and the
  // candidates gone before (of two standing for one another on an edge, the first goes).
  std::vector<std::pair<std::uint32_t, std::uint32_t>> members;  // root, facet
  for (std::uint32_t i = 0; i < thin.size(); ++i) {
    if (!kept[i]) continue;
    const std::uint32_t r = pieces.root(i);
    if (size[r] < min_triangles && meets[r]) members.emplace_back(r, i);
  }
  std::sort(members.begin(), members.end());
  struct Piece {
    IdTriangle least;
    std::size_t begin, end;  // its facets in `members`
    bool operator<(const Piece& o) const { return least < o.least; }
  };
  std::vector<Piece> order;
  for (std::size_t b = 0; b < members.size();) {
    std::size_t e = b;
    IdTriangle least = sorted_ids(thin[members[b].second]);
    for (; e < members.size() && members[e].first == members[b].first; ++e) least = std::min(least, sorted_ids(thin[members[e].second]));
    order.push_back({least, b, e});
    b = e;
  }
  std::sort(order.begin(), order.end());
  std::vector<std::uint32_t> gone(edges.size(), 0);  // triangles dropped on an edge so far
  std::vector<std::pair<std::uint32_t, std::uint32_t>> on;  // the piece's facets on its meeting edges
  std::size_t dropped = 0;
  for (const Piece& p : order) {
    on.clear();
    for (std::size_t m = p.begin; m < p.end; ++m) {
      const std::uint32_t i = members[m].second;
      for (int k = 0; k < 3; ++k)
        if (meeting(i, edge_of[3 * i + k])) on.emplace_back(edge_of[3 * i + k], 1);
    }
    std::sort(on.begin(), on.end());
    std::size_t distinct = 0;
    for (std::size_t u = 0; u < on.size(); ++u) {
      if (distinct > 0 && on[distinct - 1].first == on[u].first) {
        ++on[distinct - 1].second;
      } else {
        on[distinct++] = on[u];
      }
    }
    on.resize(distinct);
    const bool goes = std::all_of(on.begin(), on.end(), [&](const auto& e) {
      return uses[e.first] + others[e.first] >= e.second + gone[e.first] + 2;
    });
    if (!goes) continue;
    for (const auto& [e, count] : on) gone[e] += count;
    for (std::size_t m = p.begin; m < p.end; ++m) kept[members[m].second] = false;
    dropped += p.end - p.begin;
  }
  return dropped;
}

void SheetMeasure::add(const Vec3& a, const Vec3& b, const Vec3& c) {
  if (count == 0) origin = a;
  const Vec3 n = cross(sub(b, a), sub(c, a));
  using core::add;  // not this member
  normal = add(normal, n);
  area += std::sqrt(dot(n, n));
  moment += dot(sub(a, origin), n);
  corners = add(corners, add(add(sub(a, origin), sub(b, origin)), sub(c, origin)));
  count += 3;
}

bool faces_forward(const SheetMeasure& m) {
  if (std::sqrt(dot(m.normal, m.normal)) < m.area / 2) {
    const Vec3 mean{m.corners.x / m.count, m.corners.y / m.count, m.corners.z / m.count};
    return m.moment - dot(mean, m.normal) >= 0;
  }
  const Vec3& n = m.normal;
  const double lean = std::abs(n.x) >= std::max(std::abs(n.y), std::abs(n.z)) ? n.x
                      : std::abs(n.y) >= std::abs(n.z)                        ? n.y
                                                                              : n.z;
  return lean >= 0;
}

void orient_sheets(std::vector<IdTriangle>& sheets, const std::function<Vec3(std::uint32_t)>& position,
                   const EdgeDirection& traversed) {
  // In the order of sorted vertex ids, whatever order, rotation and orientation the facets come
  // in, so that the result depends on the facets' vertices only (the streaming engine gathers
  // them in another order, and in the bounded regime from cells with scaffolding behind them).
  {
    std::vector<IdTriangle> by_ids;
    by_ids.reserve(sheets.size());
    for (std::uint32_t i : order_by_sorted_ids(sheets)) by_ids.push_back(sheets[i]);
    sheets.swap(by_ids);
  }
  const std::vector<std::uint32_t> across = TriangleEdges(sheets).across();
  const std::vector<IdTriangle> as_given(sheets);  // the sides `across` numbers
  std::vector<bool> done(sheets.size(), false);
  std::vector<std::uint32_t> queue;
  // Each triangle of the queue oriented, from its first on: its neighbours across edges of two
  // triangles, not yet oriented, traverse their shared edge backward and join the queue.
  auto spread = [&](std::size_t from) {
    for (std::size_t q = from; q < queue.size(); ++q) {
      const IdTriangle t = sheets[queue[q]];
      const IdTriangle& given = as_given[queue[q]];
      for (int k = 0; k < 3; ++k) {
        // t's k-th side as given: t was rotated, so find the side by its key.
        const std::uint64_t key = edge_key(t[k], t[(k + 1) % 3]);
        int side = 0;
        while (side < 2 && edge_key(given[side], given[side + 1]) != key) ++side;
        const std::uint32_t n = across[3 * queue[q] + side];
        if (n == TriangleEdges::kNone || done[n]) continue;
        done[n] = true;
        // Rotated to start at its smallest id, so that the order its edges are visited in, which
        // decides between two paths of a sheet that cannot be oriented, does not depend on the
        // input's rotation.
        if (traverses(sheets[n], t[k], t[(k + 1) % 3])) std::swap(sheets[n][1], sheets[n][2]);
        std::rotate(sheets[n].begin(), std::min_element(sheets[n].begin(), sheets[n].end()), sheets[n].end());
        queue.push_back(n);
      }
    }
  };
  if (traversed) {
    // Along triangles written before: each triangle on an edge they go along faces the way that
    // continues them (the way most of its such edges say; on a noisy sheet a few written edges
    // are ambiguous, two written triangles on one edge), and its sheet spreads from all of them
    // at once, so that where a sheet meets written triangles at two places that disagree (the
    // part decided apart differs a little from the whole) the two ways meet in between.
    for (std::uint32_t i = 0; i < sheets.size(); ++i) {
      IdTriangle t = sorted_ids(sheets[i]);
      int agree = 0, against = 0;
      for (int k = 0; k < 3; ++k) {
        const int way = traversed(t[k], t[(k + 1) % 3]);
        agree += way < 0;
        against += way > 0;
      }
      if (agree == 0 && against == 0) continue;
      if (against > agree) std::swap(t[1], t[2]);
      sheets[i] = t;
      done[i] = true;
      queue.push_back(i);
    }
    spread(0);
  }
  // Elsewhere each connected sheet faces forward.
  for (std::uint32_t root = 0; root < sheets.size(); ++root) {
    if (done[root]) continue;
    done[root] = true;
    sheets[root] = sorted_ids(sheets[root]);
    const std::size_t first = queue.size();
    queue.push_back(root);
    spread(first);
    SheetMeasure measure;
    for (std::size_t q = first; q < queue.size(); ++q) {
      const IdTriangle& t = sheets[queue[q]];
      measure.add(position(t[0]), position(t[1]), position(t[2]));
    }
    if (!faces_forward(measure))
      for (std::size_t q = first; q < queue.size(); ++q) std::swap(sheets[queue[q]][1], sheets[queue[q]][2]);
  }
}

std::size_t restore_rim_samples(const std::vector<IdTriangle>& thin, std::vector<bool>& kept,
                                const std::vector<IdTriangle>& also,
                                const std::function<std::uint32_t(std::uint32_t, std::uint32_t)>& others_on) {
  if (std::none_of(kept.begin(), kept.end(), [](bool k) { return k; }) && also.empty()) return 0;
  const std::uint32_t n = static_cast<std::uint32_t>(thin.size());
  std::vector<IdTriangle> all(thin);  // the facets, then `also`
  all.insert(all.end(), also.begin(), also.end());
  // The edges and the pieces: the facets and `also` joined across their edges. A sample counts as
  // held within its piece only, as the stream, deciding one piece at a time, sees it.
  const TriangleEdges edges(all);
  UnionFind pieces = edges.components();
  // The samples a dropped facet may hold alone: its corners as pairs (piece, vertex), numbered;
  // only theirs are counted (on a clean sheet a few thousand of millions of corners).
  std::vector<std::pair<IdTriangle, std::uint32_t>> order;  // the dropped facets by sorted ids
  std::vector<bool> at_dropped;                              // by vertex id
  for (std::uint32_t i = 0; i < n; ++i) {
    if (kept[i]) continue;
    order.emplace_back(sorted_ids(thin[i]), i);
    for (std::uint32_t v : thin[i]) {
      if (v >= at_dropped.size()) at_dropped.resize(std::size_t(v) + 1, false);
      at_dropped[v] = true;
    }
  }
  auto corner_key = [&](std::uint32_t i, int k) { return (std::uint64_t(pieces.root(i)) << 32 | all[i][k]) + 1; };  // never 0
  EdgeIndex corners(3 * order.size());
  for (const auto& [ids, i] : order)
    for (int k = 0; k < 3; ++k) corners.insert(corner_key(i, k));
  auto corner = [&](std::uint32_t i, int k) {  // its number, or kNone for a corner no dropped facet has
    const std::uint32_t v = all[i][k];
    return v < at_dropped.size() && at_dropped[v] ? corners.find(corner_key(i, k)) : EdgeIndex::kNone;
  };
  std::vector<std::uint32_t> kept_on(edges.size(), 0), kept_at(corners.size(), 0);  // kept and `also`
  auto count = [&](std::uint32_t i) {
    for (int k = 0; k < 3; ++k) {
      ++kept_on[edges.edge_of[3 * i + k]];
      const std::uint32_t c = corner(i, k);
      if (c != EdgeIndex::kNone) ++kept_at[c];
    }
  };
  for (std::uint32_t i = 0; i < all.size(); ++i)
    if (i >= n || kept[i]) count(i);
  std::sort(order.begin(), order.end());
  std::vector<std::uint32_t> rank_of(n, EdgeIndex::kNone);  // a dropped facet's place in `order`
  for (std::uint32_t r = 0; r < order.size(); ++r) rank_of[order[r].second] = r;
  // Facet i's edge k joins it to the rim and its opposite vertex is a sample it alone holds.
  auto ear = [&](std::uint32_t i, int k) {
    const IdTriangle& t = thin[i];
    const std::uint32_t a = t[k], b = t[(k + 1) % 3], w = t[(k + 2) % 3];
    return kept_on[edges.edge_of[3 * i + k]] == 1 && kept_at[corner(i, (k + 2) % 3)] == 0 &&
           others_on(a, b) == 0 && others_on(b, w) == 0 && others_on(w, a) == 0;
  };
  auto qualifies = [&](std::uint32_t i) { return i < n && !kept[i] && (ear(i, 0) || ear(i, 1) || ear(i, 2)); };
  // A facet qualifies only from the start or once a facet on one of its edges is kept again; the
  // first that qualifies, by rank, is taken each time.
  std::priority_queue<std::uint32_t, std::vector<std::uint32_t>, std::greater<>> next;
  for (std::uint32_t r = 0; r < order.size(); ++r)
    if (qualifies(order[r].second)) next.push(r);
  std::size_t restored = 0;
  while (!next.empty()) {
    const std::uint32_t i = order[next.top()].second;
    next.pop();
    if (!qualifies(i)) continue;
    kept[i] = true;
    count(i);
    ++restored;
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t e = edges.edge_of[3 * i + k];
      for (std::uint32_t u = edges.start[e]; u < edges.start[e + 1]; ++u)
        if (qualifies(edges.on[u])) next.push(rank_of[edges.on[u]]);
    }
  }
  return restored;
}

}  // namespace convect::core
