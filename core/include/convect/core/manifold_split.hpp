#pragma once
// Making a mesh manifold where its surface touches itself (issue 3, "manifold output"; paper
// 000 section 3.4: the pseudo-surface may share vertices and edges between sheets): the sheets
// through an edge of three or more triangles are paired around it, and every vertex is
// duplicated once per fan of its triangles.
#include <cstdint>
#include <utility>
#include <vector>

#include "convect/core/geometry_types.hpp"

namespace convect::core {

struct SplitCounts {
  std::uint64_t paired_edges = 0;     // edges of three or more triangles whose sheets were paired
  std::uint64_t added_vertices = 0;   // copies made for the second and later fans of a vertex
  std::uint64_t pinched_edges = 0;    // of those, groups of triangles pinch_pairs re-paired
  std::uint64_t untangled_edges = 0;  // edges paired another way so that the fans at their ends
                                      // pass them fewer times (split_non_manifold)
  std::uint64_t remaining_non_manifold_edges = 0;  // pairs that still share both end vertices
  /// For each added vertex, in order (they are appended), the vertex it copies.
  std::vector<std::uint32_t> copies_of;
};

/// Splits `mesh` in place. Around an edge of three or more triangles, ordered by angle, two
/// consecutive triangles continue each other when they traverse the edge in opposite directions
/// and their normals face away from the wedge between them (they bound the inside of the same
/// solid); a two-triangle edge joins its triangles when they traverse it in opposite directions.
/// Where one fan at each end of an edge holds the same 3 or 4 of its triangles and no other (a
/// tube squeezed to the edge), their pairs are those of pinch_pairs instead. An edge of at most six
/// triangles still left with more than two between the same fans of its ends (tangled) is paired
/// another way that keeps the orientation, when one leaves fewer tangled edges at its two ends.
/// A vertex gets one copy per group of its triangles joined across its edges. Triangles keep
/// their order and orientation; normals, when present, are copied with their vertex.
/// Throws InvalidInput for a mesh of more than (2^31 - 1) / 3 triangles (an edge use packs a
/// side, 3 * triangle + k, and a direction bit in 32 bits).
SplitCounts split_non_manifold(Mesh& mesh);

/// A triangle around an edge (a, b): whether it traverses the edge a -> b, and its third corner.
struct EdgeTriangle {
  bool forward;
  Vec3 apex;
};

/// The rule split_non_manifold applies at one edge, for callers that see a vertex's triangles
/// one vertex at a time (the streaming writer): the pairs of indices into `around` whose
/// triangles continue each other across the edge from `a` to `b`, ascending. The result does not
/// depend on which end is called `a` nor on the order of `around`, even where apexes tie in
/// angle up to rounding: both ends of an edge must pair its triangles alike.
std::vector<std::pair<std::size_t, std::size_t>> continuing_pairs(const Vec3& a, const Vec3& b,
                                                                  const std::vector<EdgeTriangle>& around);

/// The groups of an edge's triangles (`around`, paired into `pairs` by continuing_pairs) that are
/// all the triangles of one fan at one end (fan[k]: the fan of triangle k there), 3 or 4 of them,
/// which pinch_pairs would pair otherwise. Indices ascending. A group that is a candidate at both
/// ends is pinched.
std::vector<std::vector<std::size_t>> pinch_candidates(const std::vector<EdgeTriangle>& around,
                                                       const std::vector<std::pair<std::size_t, std::size_t>>& pairs,
                                                       const std::vector<std::uint32_t>& fan);
/// `pairs` with those inside each group of `pinched` replaced by pinch_pairs' answer for it.
std::vector<std::pair<std::size_t, std::size_t>> pinched_pairs(const std::vector<EdgeTriangle>& around,
                                                              const std::vector<std::pair<std::size_t, std::size_t>>& pairs,
                                                              const std::vector<std::vector<std::size_t>>& pinched);

/// The pairs for an edge of three or four triangles that continuing_pairs paired into `pairs`
/// and whose every triangle lies in one fan at each end of the edge, so that the vertices cannot
/// come apart: four triangles in two pairs are paired the other way, each backward one with the
/// other forward one; three, a pair and one left alone, get the lone one paired with the one of
/// the pair it can continue. Either way the fans at both ends pass the edge once each. Other
/// edges keep `pairs`.
std::vector<std::pair<std::size_t, std::size_t>> pinch_pairs(const std::vector<EdgeTriangle>& around,
                                                            const std::vector<std::pair<std::size_t, std::size_t>>& pairs);

/// The most triangles an edge may have for split_non_manifold to untangle it (the pairings to try
/// grow as the factorial of half of them).
constexpr std::size_t kMaxUntangledTriangles = 6;

/// Every pairing of the triangles `around` the edge from `a` to `b` in which each pair joins a
/// backward one with a forward one (pairs as (backward, forward) indices into `around`,
/// ascending) and as many as possible are paired. The order is fixed by the triangles' apexes
/// (two on one apex by their direction from the edge's lesser end), whatever the order of
/// `around` and whichever end is called a: split_non_manifold takes the first that untangles an
/// edge, and the streaming writer, which sees the triangles in another order, must take the same.
std::vector<std::vector<std::pair<std::size_t, std::size_t>>> orientable_pairings(const Vec3& a, const Vec3& b,
                                                                                  const std::vector<EdgeTriangle>& around);

/// Whether more than two of an edge's triangles lie between the same fans of its ends: ends[k]
/// names the fans of triangle k at the edge's two ends (a tangled edge, split_non_manifold).
bool passes_more_than_twice(std::vector<std::pair<std::uint64_t, std::uint64_t>> ends);

}  // namespace convect::core
