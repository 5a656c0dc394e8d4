#pragma once
// Mesh files: writing PLY (binary little endian, the default, or ascii), OFF and OBJ, and point
// sets as XYZ; reading PLY, OFF and OBJ meshes (reference surfaces for tests and evaluation).
#include <optional>
#include <string>

#include "convect/core/geometry_types.hpp"

namespace convect::core {

/// `xyz` holds points only: one "x y z[ nx ny nz]" line per vertex.
enum class MeshFormat { ply_binary, ply_ascii, off, obj, xyz };

/// The format for `path` from its extension: .ply -> ply_binary, .off, .obj. Throws OutputError
/// for any other extension.
MeshFormat mesh_format_for_path(const std::string& path);

/// Parses a format name as given on a command line: "ply", "ply-ascii", "off", "obj"; nullopt for
/// anything else.
std::optional<MeshFormat> parse_mesh_format(const std::string& name);

/// Writes `mesh` to `path`. The data goes to a temporary file in the same folder, renamed to `path`
/// only when complete: on any failure the temporary file is removed, nothing is left under `path`,
/// and OutputError is thrown. On Linux the temporary file has no name until it is complete
/// (O_TMPFILE, where the file system has it): a process killed while writing leaves nothing. PLY
/// vertices are written as float when every coordinate is exactly a float, as double otherwise;
/// normals are written when `mesh.normals` is not empty (as floats: PLY nx ny nz, NOFF, OBJ vn).
/// Text formats write the shortest decimal form that reads back as the same double. A mesh that is
/// not well formed (a triangle index >= vertices.size(), a normal count other than the vertex
/// count, a non-finite vertex, triangles for `xyz`) throws std::invalid_argument before anything
/// is written.
void write_mesh(const std::string& path, const Mesh& mesh, MeshFormat format);

/// Reads a mesh (vertices and faces; polygons are split into fans of triangles). Normals are read
/// from PLY nx ny nz and NOFF, not from OBJ. Throws InputError as the point readers do, and for face
/// indices out of range.
Mesh read_mesh(const std::string& path);

}  // namespace convect::core
