#pragma once
// Combinatorial figures of a triangle mesh: connected components and edge manifoldness.
#include <cstdint>

#include "convect/core/geometry_types.hpp"

namespace convect::core {

/// The number of connected components of the triangles of `mesh`, two triangles being connected
/// when they share a vertex. Vertices used by no triangle are not counted.
std::uint64_t count_components(const Mesh& mesh);

/// How many undirected edges have one triangle (boundary), two (manifold), more (non-manifold).
struct EdgeCounts {
  std::uint64_t boundary = 0;
  std::uint64_t manifold = 0;
  std::uint64_t non_manifold = 0;
};
EdgeCounts count_edges(const Mesh& mesh);

}  // namespace convect::core
