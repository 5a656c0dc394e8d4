#pragma once
// Writing a mesh whose vertices and triangles arrive piece by piece, without holding them: they
// go to two temporary files beside the output (scratch_file.hpp: nameless once open, so nothing
// is left behind however the process ends) and are joined into the final file by finish().
#include <cstdint>
#include <cstdio>
#include <string>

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

  /// Appends a vertex (and its normal, which must be given exactly when the writer has normals);
  /// returns its index in the output.
  std::uint32_t add_vertex(const Vec3& position, const Vec3* normal = nullptr);
  /// Appends a triangle of indices returned by add_vertex.
  void add_triangle(const Triangle& triangle);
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
  std::uint64_t vertices_ = 0, triangles_ = 0;
  bool all_float_ = true;
};

}  // namespace convect::core
