#pragma once
// Connected components of a triangle mesh.
#include <cstdint>

#include "convect/core/geometry_types.hpp"

namespace convect::core {

/// The number of connected components of the triangles of `mesh`, two triangles being connected
/// when they share a vertex. Vertices used by no triangle are not counted.
std::uint64_t count_components(const Mesh& mesh);

}  // namespace convect::core
