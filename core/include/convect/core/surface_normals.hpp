#pragma once
// Per-vertex normals from the surface (issue 3, "normals"): the sum of the area vectors of a
// vertex's fan of triangles, oriented like the triangles. Summed in a canonical order, so that
// the in-core mesh and the streamed one (whose vertices are written one fan at a time) get the
// same bits.
#include <array>
#include <cstdint>
#include <vector>

#include "convect/core/geometry_types.hpp"

namespace convect::core {

/// The unit normal of a fan given its triangles' corners (each in its oriented order); (0,0,0)
/// when the area vectors cancel. Reorders `triangles`.
Vec3 fan_normal(std::vector<std::array<Vec3, 3>>& triangles);

/// The normal of every vertex of `mesh`, each vertex's triangles taken as one fan (as after
/// split_non_manifold); (0,0,0) for a vertex no triangle uses.
std::vector<Vec3> vertex_normals(const Mesh& mesh);
/// The same for the mesh (vertices, triangles).
std::vector<Vec3> vertex_normals(const std::vector<Vec3>& vertices, const std::vector<Triangle>& triangles);

/// Brings `normals`, computed on an earlier state of `mesh`, up to date: sized to the mesh's
/// vertices (new ones start at (0,0,0)), with the normals of the vertices in `changed`, those
/// whose fans differ from that state, computed again. The others keep their bits, which are
/// those vertex_normals gives for an unchanged fan.
void update_vertex_normals(const Mesh& mesh, const std::vector<std::uint32_t>& changed, std::vector<Vec3>& normals);

}  // namespace convect::core
