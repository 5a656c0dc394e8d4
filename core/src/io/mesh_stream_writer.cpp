#include "convect/core/mesh_stream_writer.hpp"


#include <cerrno>
#include <cstring>
#include <limits>
#include <stdexcept>

#include "convect/core/error.hpp"
#include "convect/core/scratch_file.hpp"
#include "io/mesh_data.hpp"

namespace convect::core {
namespace {

/// The two temporary files as MeshData, read back in order.
class SpooledMesh : public io::MeshData {
 public:
  SpooledMesh(std::FILE* vertices, std::FILE* triangles, std::uint64_t nv, std::uint64_t nt, bool all_float,
              bool normals, const std::string& path)
      : vertices_(vertices), triangles_(triangles), nv_(nv), nt_(nt), all_float_(all_float), normals_(normals),
        path_(path) {}
  std::size_t vertex_count() const override { return nv_; }
  std::size_t triangle_count() const override { return nt_; }
  bool has_normals() const override { return normals_; }
  bool all_float() const override { return all_float_; }
  void vertices(const VertexVisitor& visit) const override {
    std::rewind(vertices_);
    Vec3 p, n;
    for (std::uint64_t i = 0; i < nv_; ++i) {
      read(vertices_, &p, sizeof p);
      if (normals_) read(vertices_, &n, sizeof n);
      visit(p, normals_ ? &n : nullptr);
    }
  }
  void triangles(const TriangleVisitor& visit) const override {
    std::rewind(triangles_);
    Triangle t;
    for (std::uint64_t i = 0; i < nt_; ++i) {
      read(triangles_, t.data(), sizeof t);
      visit(t);
    }
  }

 private:
  void read(std::FILE* f, void* data, std::size_t size) const {
    if (std::fread(data, size, 1, f) != 1) throw OutputError(path_, "cannot read back a temporary file");
  }
  std::FILE* vertices_;
  std::FILE* triangles_;
  std::uint64_t nv_, nt_;
  bool all_float_;
  bool normals_;
  const std::string& path_;
};

}  // namespace

MeshStreamWriter::MeshStreamWriter(std::string path, MeshFormat format, bool normals)
    : path_(std::move(path)),
      format_(format),
      normals_(normals),
      vertex_file_(open_scratch_file(path_ + ".vertices.tmp-", path_)),
      triangle_file_(open_scratch_file(path_ + ".triangles.tmp-", path_)) {}

MeshStreamWriter::~MeshStreamWriter() = default;

void MeshStreamWriter::write(std::FILE* file, const void* data, std::size_t size) {
  if (std::fwrite(data, size, 1, file) != 1)
    throw OutputError(path_, std::string("cannot write a temporary file: ") + std::strerror(errno));
}

std::uint32_t MeshStreamWriter::add_vertex(const Vec3& position, const Vec3* normal) {
  if (vertices_ >= std::numeric_limits<std::int32_t>::max()) throw OutputError(path_, "too many vertices");
  if ((normal != nullptr) != normals_)
    throw std::invalid_argument(normals_ ? "MeshStreamWriter: a vertex without its normal" : "MeshStreamWriter: a normal for a writer without normals");
  all_float_ = all_float_ && io::is_float(position);
  write(vertex_file_.get(), &position, sizeof position);
  if (normal) write(vertex_file_.get(), normal, sizeof *normal);
  return static_cast<std::uint32_t>(vertices_++);
}

void MeshStreamWriter::add_triangle(const Triangle& triangle) {
  for (std::uint32_t v : triangle)
    if (v >= vertices_) throw std::invalid_argument("MeshStreamWriter: triangle uses a vertex not added yet");
  write(triangle_file_.get(), triangle.data(), sizeof triangle);
  ++triangles_;
}

void MeshStreamWriter::finish() {
  if (std::fflush(vertex_file_.get()) != 0 || std::fflush(triangle_file_.get()) != 0)
    throw OutputError(path_, std::string("cannot write a temporary file: ") + std::strerror(errno));
  const SpooledMesh spooled(vertex_file_.get(), triangle_file_.get(), vertices_, triangles_, all_float_, normals_, path_);
  io::write_mesh_data(path_, spooled, format_);
}

}  // namespace convect::core
