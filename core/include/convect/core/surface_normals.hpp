#pragma once
// Per-vertex normals from the surface (issue 3, "normals"): the sum of the area vectors of a
// vertex's fan of triangles, oriented like the triangles. Summed in a canonical order, so that
// the in-core mesh and the streamed one (whose vertices are written one fan at a time) get the
// same bits.
#include <array>
#include <vector>

#include "convect/core/geometry_types.hpp"

namespace convect::core {

/// The unit normal of a fan given its triangles' corners (each in its oriented order); (0,0,0)
/// when the area vectors cancel. Reorders `triangles`.
Vec3 fan_normal(std::vector<std::array<Vec3, 3>>& triangles);

/// The normal of every vertex of `mesh`, each vertex's triangles taken as one fan (as after
/// split_non_manifold); (0,0,0) for a vertex no triangle uses.
std::vector<Vec3> vertex_normals(const Mesh& mesh);

}  // namespace convect::core
