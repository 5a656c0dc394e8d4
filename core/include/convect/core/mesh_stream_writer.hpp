#pragma once
// Writing a mesh whose vertices and triangles arrive piece by piece, without holding them: they
// go to two temporary files beside the output (scratch_file.hpp: nameless once open, so nothing
// is left behind however the process ends) and are joined into the final file by finish().
#include <cstdint>
#include <cstdio>
#include <string>
#include <unordered_set>

#include "convect/core/geometry_types.hpp"
#include "convect/core/mesh_io.hpp"
#include "convect/core/scratch_file.hpp"

namespace convect::core {

class MeshStreamWriter {
 public:
  /// Creates the temporary files next to `path`. Throws OutputError when that fails. With
  /// `normals`, every vertex comes with a normal, written as write_mesh writes them.
  MeshStreamWriter(std::string path, MeshFormat format, bool normals = false);
  /// Closes (so frees) the temporary files; `path` is untouched unless finish() succeeded.
  ~MeshStreamWriter();
  MeshStreamWriter(const MeshStreamWriter&) = delete;
  MeshStreamWriter& operator=(const MeshStreamWriter&) = delete;

  /// Appends a vertex (and its normal, which must be given exactly when the writer has normals;
  /// std::invalid_argument otherwise, or for a coordinate that is not finite);
  /// returns its index in the output. A `group` other than 0 names vertices and triangles whose
  /// orientation reverse() may turn before finish().
  std::uint32_t add_vertex(const Vec3& position, const Vec3* normal = nullptr, std::uint32_t group = 0);
  /// Appends a triangle of indices returned by add_vertex.
  void add_triangle(const Triangle& triangle, std::uint32_t group = 0);
  /// The triangles of `group` are written reversed, and its vertices' normals turned.
  void reverse(std::uint32_t group) { reversed_.insert(group); }
  /// Writes the final file (same formats and guarantees as write_mesh).
  void finish();

  std::uint64_t vertices() const { return vertices_; }
  std::uint64_t triangles() const { return triangles_; }

 private:
  void write(std::FILE* file, const void* data, std::size_t size);

  std::string path_;
  MeshFormat format_;
  bool normals_;
  ScratchFile vertex_file_;
  ScratchFile triangle_file_;
  /// The vertices and triangles of a group, by index (increasing): few, most have none.
  ScratchFile vertex_groups_;
  ScratchFile triangle_groups_;
  std::unordered_set<std::uint32_t> reversed_;
  std::uint64_t vertices_ = 0, triangles_ = 0;
  bool all_float_ = true;
};

}  // namespace convect::core
