#pragma once
// What the mesh format writers read: vertices then triangles, visited in order, from memory
// (write_mesh) or from temporary files (MeshStreamWriter).
#include <functional>
#include <string>

#include "convect/core/geometry_types.hpp"
#include "convect/core/mesh_io.hpp"

namespace convect::core::io {

class MeshData {
 public:
  using VertexVisitor = std::function<void(const Vec3& position, const Vec3* normal)>;
  using TriangleVisitor = std::function<void(const Triangle&)>;
  virtual ~MeshData() = default;
  virtual std::size_t vertex_count() const = 0;
  virtual std::size_t triangle_count() const = 0;
  virtual bool has_normals() const = 0;
  /// True when every coordinate is exactly a float (PLY then stores floats).
  virtual bool all_float() const = 0;
  virtual void vertices(const VertexVisitor& visit) const = 0;
  virtual void triangles(const TriangleVisitor& visit) const = 0;
};

/// True when the three coordinates of `p` are exactly floats.
bool is_float(const Vec3& p);

/// Writes `mesh` to `path` through a temporary file renamed when complete (see write_mesh).
void write_mesh_data(const std::string& path, const MeshData& mesh, MeshFormat format);

}  // namespace convect::core::io
