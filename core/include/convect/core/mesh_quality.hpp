#pragma once
// What a user checks in a reconstructed mesh (issue 3's evaluator): manifoldness, orientation,
// topology, enclosed volume, and one-sided distances to a reference surface or point set.
#include <cstdint>
#include <vector>

#include "convect/core/geometry_types.hpp"

namespace convect::core {

struct MeshQuality {
  std::uint64_t vertices = 0;   // used by some triangle
  std::uint64_t triangles = 0;
  std::uint64_t degenerate_triangles = 0;  // a repeated vertex or zero area
  std::uint64_t duplicate_triangles = 0;   // the same three vertices as an earlier triangle
  std::uint64_t edges = 0;
  std::uint64_t boundary_edges = 0;        // one triangle
  std::uint64_t non_manifold_edges = 0;    // three or more triangles
  /// Vertices whose triangles form more than one fan (their link is not connected).
  std::uint64_t non_manifold_vertices = 0;
  /// Two-triangle edges that both triangles traverse in the same direction.
  std::uint64_t inconsistent_edges = 0;
  std::uint64_t components = 0;            // triangles connected through shared vertices
  std::int64_t euler_characteristic = 0;   // vertices - edges + triangles
  /// Sum of the signed volumes of the tetrahedra (origin, triangle): positive when a closed
  /// mesh's triangles face outward.
  double signed_volume = 0;
};

MeshQuality evaluate_mesh(const Mesh& mesh);

/// Mean, 95th percentile and maximum of a set of distances, and the point farthest away.
struct DistanceStats {
  std::uint64_t samples = 0;
  double mean = 0, p95 = 0, max = 0;
  Vec3 farthest{0, 0, 0};
};

/// Points on `mesh`: its vertices used by a triangle, plus `count` area-weighted random points on
/// its triangles (seeded).
std::vector<Vec3> sample_surface(const Mesh& mesh, std::size_t count, std::uint64_t seed);

/// The distance from each of `points` to the nearest point of `mesh`'s triangles (degenerate
/// ones skipped). Throws InvalidInput when `mesh` has no non-degenerate triangle.
DistanceStats distances_to_mesh(const std::vector<Vec3>& points, const Mesh& mesh);

/// The triangles of `a` that `b` does not have, compared by the exact coordinates of their
/// vertices in order up to rotation (orientation counts; vertex numbering does not), with
/// multiplicity: how far a streamed result is from the in-core one.
std::uint64_t triangles_not_in(const Mesh& a, const Mesh& b);

/// The distance from each of `points` to the nearest of `targets`. Throws InvalidInput when
/// `targets` is empty.
DistanceStats distances_to_points(const std::vector<Vec3>& points, const std::vector<Vec3>& targets);

}  // namespace convect::core
