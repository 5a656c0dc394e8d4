#pragma once
// Thin parts (paper 000 section 3.2): facets the convection reached from both sides, each found
// Gabriel from both ("coupled half-facets that both meet the Gabriel property"). An open sheet
// (a scan of a surface with boundaries) is nothing but thin facets; a volume gets a few small
// ones where its sweep met itself. The paper: "the most natural thing to do is to pursue and
// complete the convection process on these thin parts, starting from their boundary (an edge
// adjacent to only 2 coupled half-facets)". Here that convection runs in the sheet, one
// dimension down: a thin facet whose edge e has no other facet of the result is opened across e
// when its third vertex lies strictly inside the circle of diameter e (the 2D oriented Gabriel
// test: its angle there is obtuse), which frees its two other edges, and so on. What survives is
// kept as a wanted sheet; a volume's thin facets, slivers hanging off it, are opened away.
//
// The result is a closure (opening only frees edges), so it does not depend on the order in which
// the facets are opened. The streaming engine runs the same functions on each sheet once it is
// complete (streaming/src/held_sheets.hpp).
#include <algorithm>
#include <array>
#include <cstdint>
#include <cstdlib>
#include <functional>
#include <memory>
#include <utility>
#include <vector>

#include "convect/core/geometry_types.hpp"
#include "convect/core/union_find.hpp"

namespace convect::core {

using IdTriangle = std::array<std::uint32_t, 3>;

/// t's ids in increasing order: the triangle whatever its rotation and orientation, the key the
/// sheet steps order by so that their results depend on neither.
inline IdTriangle sorted_ids(IdTriangle t) {
  std::sort(t.begin(), t.end());
  return t;
}

/// True when thin facet t opens across its edge (t[k], t[k+1]): the third vertex lies strictly
/// inside the circle of diameter that edge (exact predicate).
bool opens_across(const std::array<Vec3, 3>& t, int k);

/// The places of `triangles` in increasing order of their sorted ids, ties in their own order
/// (two radix sorts of the keys: the largest id, then the two others).
std::vector<std::uint32_t> order_by_sorted_ids(const std::vector<IdTriangle>& triangles);

/// Whether triangle t goes through its edge from a to b (else from b to a).
inline bool traverses(const IdTriangle& t, std::uint32_t a, std::uint32_t b) {
  return (t[0] == a && t[1] == b) || (t[1] == a && t[2] == b) || (t[2] == a && t[0] == b);
}

/// The key of the undirected edge (a, b).
inline std::uint64_t edge_key(std::uint32_t a, std::uint32_t b) {
  return a < b ? (std::uint64_t(a) << 32 | b) : (std::uint64_t(b) << 32 | a);
}

/// Undirected edges (edge_key) numbered 0, 1, ... as they are inserted, in a flat open-addressing
/// table, for keys that come one at a time (the streaming refill's faces; the sheet steps, given
/// all their triangles at once, sort the keys instead: TriangleEdges). A slot holds a key with
/// its number, one cache line for a lookup; the table's pages come zeroed from the system
/// (calloc), not written first.
class EdgeIndex {
 public:
  static constexpr std::uint32_t kNone = ~std::uint32_t{0};
  /// Room for `expected` edges without growing.
  explicit EdgeIndex(std::size_t expected);
  /// The number of edge `key`, a new one when it was not there.
  std::uint32_t insert(std::uint64_t key);
  /// The number of edge `key`, or kNone.
  std::uint32_t find(std::uint64_t key) const;
  std::size_t size() const { return keys_.size(); }
  /// The key of edge number n.
  std::uint64_t key(std::uint32_t n) const { return keys_[n]; }

 private:
  struct Slot {
    std::uint64_t key;  // 0: empty (an edge key is never 0: its ends differ)
    std::uint32_t number;
  };
  struct Free {
    void operator()(Slot* s) const { std::free(s); }
  };
  std::size_t slot(std::uint64_t key) const { return (key * 0x9E3779B97F4A7C15ull) >> shift_; }
  int shift_;
  std::size_t capacity_;
  std::unique_ptr<Slot[], Free> slots_;
  std::vector<std::uint64_t> keys_;  // by number
};

/// The edges of some triangles, numbered in increasing order of their keys (edge_key; so that the
/// numbers depend on the triangles, not their order), and the triangles on each (in increasing
/// order).
struct TriangleEdges {
  static constexpr std::uint32_t kNone = EdgeIndex::kNone;
  explicit TriangleEdges(const std::vector<IdTriangle>& triangles);
  std::vector<std::uint64_t> keys;     // edge e's key, increasing
  std::vector<std::uint32_t> edge_of;  // triangle i's edge (t[k], t[k + 1]): edge_of[3i + k]
  std::vector<std::uint32_t> start;    // the triangles on edge e: on[start[e]] .. on[start[e + 1] - 1]
  std::vector<std::uint32_t> on;
  std::size_t size() const { return keys.size(); }
  std::uint64_t key(std::uint32_t e) const { return keys[e]; }
  std::uint32_t count(std::uint32_t e) const { return start[e + 1] - start[e]; }
  /// The number of the edge of that key, or kNone.
  std::uint32_t find(std::uint64_t key) const;
  /// For each side 3i + k of the triangles, the other triangle on its edge where exactly two have
  /// it, else kNone: the sheets' breadth-first walks read a side's neighbour there, in one access.
  std::vector<std::uint32_t> across() const;
  /// The two ends of edge number e, the smaller first.
  std::pair<std::uint32_t, std::uint32_t> ends(std::uint32_t e) const {
    return {static_cast<std::uint32_t>(keys[e] >> 32), static_cast<std::uint32_t>(keys[e])};
  }
  /// The triangles' components, joined across their edges (each to the first on each edge).
  UnionFind components() const;
};

/// A count per edge of `edges`, by edge number: on(a, b) for each edge (a, b). The sheet steps
/// read such counts by number, not through a lookup per use.
using PerEdge = std::vector<std::uint32_t>;
PerEdge count_on_edges(const TriangleEdges& edges, const std::function<std::uint32_t(std::uint32_t, std::uint32_t)>& on);

/// How many triangles of a surface have each edge of some facets (surface_on_edges).
struct SurfaceOnEdges {
  std::vector<std::uint64_t> keys;    // the facets' edges (edge_key), increasing
  std::vector<std::uint32_t> counts;  // by place in `keys`
  /// The place of edge `key` in `keys`, or EdgeIndex::kNone.
  std::uint32_t find(std::uint64_t key) const;
  /// The count of edge (a, b), which must be an edge of the facets.
  std::uint32_t at(std::uint32_t a, std::uint32_t b) const { return counts.at(find(edge_key(a, b))); }
};

/// For each edge of `facets`, how many triangles of `surface` have it (a few facets against a
/// whole surface: only the edges whose two ends are facet vertices are looked up).
SurfaceOnEdges surface_on_edges(const std::vector<IdTriangle>& facets, const std::vector<IdTriangle>& surface);

/// Which of the thin facets survive the convection on thin parts, `edges` being theirs and
/// `surface_on` giving how many other facets of the result have each (never opened, they hold the
/// edges they share); position(id) gives a vertex's coordinates.
std::vector<bool> surviving_thin_facets(const std::vector<IdTriangle>& thin, const TriangleEdges& edges,
                                        const PerEdge& surface_on,
                                        const std::function<Vec3(std::uint32_t)>& position);
/// The same, `surface` being the other facets of the result.
std::vector<bool> surviving_thin_facets(const std::vector<IdTriangle>& thin, const std::vector<IdTriangle>& surface,
                                        const std::function<Vec3(std::uint32_t)>& position);

/// The smallest sheet the default surface keeps (core::ThinParts::automatic).
inline constexpr std::size_t kMinSheetTriangles = 100;

/// The default surface's test for a wanted thin part (issue 3: told apart from a volume's
/// slivers automatically): a sheet, the surviving facets joined across their edges, of at least
/// `min_triangles` facets is a surface with boundaries; a smaller one is a sliver of a volume that
/// the convection on thin parts could not open away. Measured on noisy scans of closed models
/// (100k and 1M points, noise 0.05% and 0.2% of the diagonal) the largest such sliver had 30
/// facets, against 182,214 for the sheet of the 100k shark scan. `kept` says which of `thin`
/// survived (surviving_thin_facets); those in smaller sheets are cleared. A sheet with an edge
/// `attached` says is part of a larger one decided later (streaming/src/held_sheets.hpp) and is
/// kept whatever its size. `edges` are the thin facets'.
using EdgeTest = std::function<bool(std::uint32_t, std::uint32_t)>;
void keep_large_sheets(const std::vector<IdTriangle>& thin, const TriangleEdges& edges, std::vector<bool>& kept,
                       std::size_t min_triangles, const EdgeTest& attached = {});

/// Fins (issue 3, noise): where samples scatter across a sheet, pieces of it stick out along an
/// edge of three or more triangles, which the manifold split then cuts off as loose pieces (a
/// 100k shark scan with 0.05% noise: 193 lone triangles and 20 pairs besides the sheet). The
/// pieces of the kept facets, joined across edges of exactly two kept facets and no other
/// triangle of the result (`others`, by edge number of `edges`, the thin facets'), that have
/// fewer than `min_triangles` facets and meet the rest of the result along some edge are
/// cleared from `kept`, as keep_large_sheets clears a
/// sheet that small, one at a time in the order of their least facet by sorted ids, each when
/// every edge it meets the rest along keeps two triangles or more without it and those before.
/// Returns how many facets. A piece with an edge `attached` says is never a fin (as in
/// keep_large_sheets).
std::size_t drop_sheet_fins(const std::vector<IdTriangle>& thin, const TriangleEdges& edges, std::vector<bool>& kept,
                            const PerEdge& others, std::size_t min_triangles, const EdgeTest& attached = {});

/// Rim samples (issue 3: holes at a sheet's boundary): the convection on thin parts opens a thin
/// facet whose third vertex lies inside the circle on its free edge, and at a kept sheet's rim
/// that can leave a sample on no triangle at all (the 100k shark scan: 41 samples, and its worst
/// distance from the reference to the output at such a rim corner). With `also` the triangles
/// kept besides (bubble sides, hole fillers): a facet not kept whose edge (a, b) is a free edge of
/// those and the kept facets (one of them on it and no other triangle of the result,
/// `others_on`), and whose third vertex lies on none of them in its piece (the facets and `also`
/// joined across edges: the stream decides one piece at a time) and on no other triangle along
/// its two other edges, is kept again: one at a time, the first by sorted ids of those that
/// qualify, until none does. Returns how many facets.
std::size_t restore_rim_samples(const std::vector<IdTriangle>& thin, std::vector<bool>& kept,
                                const std::vector<IdTriangle>& also,
                                const std::function<std::uint32_t(std::uint32_t, std::uint32_t)>& others_on);

/// Sorts `sheets` by their sorted vertex ids and orients them consistently: across every edge
/// exactly two of them share, the two traverse it in opposite directions where the sheet allows
/// (a Moebius band does not). Each connected sheet then faces forward (faces_forward: outward
/// where it nearly closes, else the positive side of the axis its area-weighted normal leans on
/// most; a sheet that measures neither way keeps the orientation of its first facet in that order
/// with its ids increasing), so the result does not
/// depend on the order, rotation or orientation the facets come in, and two parts of one sheet
/// oriented apart agree where they are alike (the stream decides a long sheet in parts).
/// `traversed(a, b)`, when given, says how triangles written before (a part of the sheet decided
/// earlier, streaming/src/held_sheets.hpp) go along edge (a, b): 1 from a to b, -1 from b to a, 0
/// none; a triangle on such edges continues the way most of them say (traversed the other way:
/// on a noisy sheet a few are ambiguous, two written triangles on one edge), and its sheet
/// spreads from all such triangles at once (where they disagree, the two ways meet in between).
using EdgeDirection = std::function<int(std::uint32_t, std::uint32_t)>;
/// The sums over a sheet's triangles, as they are oriented, that decide which way it faces.
struct SheetMeasure {
  Vec3 normal{0, 0, 0};  // the triangles' area vectors (cross products)
  double area = 0;       // their lengths
  Vec3 origin{0, 0, 0};  // the first corner added, which the sums below are taken from
  double moment = 0;     // (a - origin) . n: six times the volume of the cones from the origin
  Vec3 corners{0, 0, 0}; // the corners less the origin
  double count = 0;      // corners
  void add(const Vec3& a, const Vec3& b, const Vec3& c);
};
/// Whether a sheet so measured faces the way orient_sheets wants: where it nearly closes (its
/// normal less than half its area: an object scanned with holes, a cup), outward, the cones from
/// the mean of its corners to its triangles enclosing a positive volume; elsewhere toward the
/// positive side of the axis its normal leans on most (a terrain faces up).
bool faces_forward(const SheetMeasure& m);
void orient_sheets(std::vector<IdTriangle>& sheets, const std::function<Vec3(std::uint32_t)>& position,
                   const EdgeDirection& traversed = {});

}  // namespace convect::core
