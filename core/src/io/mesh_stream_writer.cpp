#include "convect/core/mesh_stream_writer.hpp"


#include <cerrno>
#include <cstring>
#include <limits>
#include <optional>
#include <utility>
#include <stdexcept>

#include "convect/core/error.hpp"
#include "convect/core/scratch_file.hpp"
#include "io/mesh_data.hpp"

namespace convect::core {
namespace {

/// Records of a group file: an index and its group.
struct GroupRecord {
  std::uint64_t index;
  std::uint32_t group;
};

/// The temporary files as MeshData, read back in order, the groups in `reversed` turned.
class SpooledMesh : public io::MeshData {
 public:
  struct Files {
    std::FILE* vertices;
    std::FILE* triangles;
    std::FILE* vertex_groups;
    std::FILE* triangle_groups;
  };
  SpooledMesh(const Files& files, std::uint64_t nv, std::uint64_t nt, bool all_float, bool normals,
              const std::unordered_set<std::uint32_t>& reversed, const std::string& path)
      : files_(files), nv_(nv), nt_(nt), all_float_(all_float), normals_(normals), reversed_(reversed), path_(path) {}
  std::size_t vertex_count() const override { return nv_; }
  std::size_t triangle_count() const override { return nt_; }
  bool has_normals() const override { return normals_; }
  bool all_float() const override { return all_float_; }
  void vertices(const VertexVisitor& visit) const override {
    std::rewind(files_.vertices);
    Turns turns(*this, files_.vertex_groups);
    Vec3 p, n;
    for (std::uint64_t i = 0; i < nv_; ++i) {
      read(files_.vertices, &p, sizeof p);
      if (normals_) read(files_.vertices, &n, sizeof n);
      if (normals_ && turns.turned(i)) n = Vec3{-n.x, -n.y, -n.z};
      visit(p, normals_ ? &n : nullptr);
    }
  }
  void triangles(const TriangleVisitor& visit) const override {
    std::rewind(files_.triangles);
    Turns turns(*this, files_.triangle_groups);
    Triangle t;
    for (std::uint64_t i = 0; i < nt_; ++i) {
      read(files_.triangles, t.data(), sizeof t);
      if (turns.turned(i)) std::swap(t[1], t[2]);
      visit(t);
    }
  }

 private:
  /// Walks a group file beside the records it numbers.
  class Turns {
   public:
    Turns(const SpooledMesh& mesh, std::FILE* groups) : mesh_(mesh), groups_(groups) {
      std::rewind(groups_);
      advance();
    }
    /// Whether record i is in a reversed group; asked for i increasing.
    bool turned(std::uint64_t i) {
      if (!next_ || next_->index != i) return false;
      const bool out = mesh_.reversed_.count(next_->group) != 0;
      advance();
      return out;
    }

   private:
    void advance() {
      GroupRecord r;
      next_.reset();
      if (mesh_.reversed_.empty() || std::fread(&r, sizeof r, 1, groups_) != 1) return;
      next_ = r;
    }
    const SpooledMesh& mesh_;
    std::FILE* groups_;
    std::optional<GroupRecord> next_;
  };
  void read(std::FILE* f, void* data, std::size_t size) const {
    if (std::fread(data, size, 1, f) != 1) throw OutputError(path_, "cannot read back a temporary file");
  }
  Files files_;
  std::uint64_t nv_, nt_;
  bool all_float_;
  bool normals_;
  const std::unordered_set<std::uint32_t>& reversed_;
  const std::string& path_;
};

}  // namespace

MeshStreamWriter::MeshStreamWriter(std::string path, MeshFormat format, bool normals)
    : path_(std::move(path)),
      format_(format),
      normals_(normals),
      vertex_file_(open_scratch_file(path_ + ".vertices.tmp-", path_)),
      triangle_file_(open_scratch_file(path_ + ".triangles.tmp-", path_)),
      vertex_groups_(open_scratch_file(path_ + ".vertex-groups.tmp-", path_)),
      triangle_groups_(open_scratch_file(path_ + ".triangle-groups.tmp-", path_)) {}

MeshStreamWriter::~MeshStreamWriter() = default;

void MeshStreamWriter::write(std::FILE* file, const void* data, std::size_t size) {
  if (std::fwrite(data, size, 1, file) != 1)
    throw OutputError(path_, std::string("cannot write a temporary file: ") + std::strerror(errno));
}

std::uint32_t MeshStreamWriter::add_vertex(const Vec3& position, const Vec3* normal, std::uint32_t group) {
  if (vertices_ >= std::numeric_limits<std::int32_t>::max()) throw OutputError(path_, "too many vertices");
  if ((normal != nullptr) != normals_)
    throw std::invalid_argument(normals_ ? "MeshStreamWriter: a vertex without its normal" : "MeshStreamWriter: a normal for a writer without normals");
  if (!std::isfinite(position.x) || !std::isfinite(position.y) || !std::isfinite(position.z))
    throw std::invalid_argument("MeshStreamWriter: vertex " + std::to_string(vertices_) + " is not finite");
  all_float_ = all_float_ && io::is_float(position);
  write(vertex_file_.get(), &position, sizeof position);
  if (normal) write(vertex_file_.get(), normal, sizeof *normal);
  if (group != 0) {
    const GroupRecord r{vertices_, group};
    write(vertex_groups_.get(), &r, sizeof r);
  }
  return static_cast<std::uint32_t>(vertices_++);
}

void MeshStreamWriter::add_triangle(const Triangle& triangle, std::uint32_t group) {
  for (std::uint32_t v : triangle)
    if (v >= vertices_) throw std::invalid_argument("MeshStreamWriter: triangle uses a vertex not added yet");
  write(triangle_file_.get(), triangle.data(), sizeof triangle);
  if (group != 0) {
    const GroupRecord r{triangles_, group};
    write(triangle_groups_.get(), &r, sizeof r);
  }
  ++triangles_;
}

void MeshStreamWriter::finish() {
  for (std::FILE* f : {vertex_file_.get(), triangle_file_.get(), vertex_groups_.get(), triangle_groups_.get()})
    if (std::fflush(f) != 0)
      throw OutputError(path_, std::string("cannot write a temporary file: ") + std::strerror(errno));
  const SpooledMesh spooled({vertex_file_.get(), triangle_file_.get(), vertex_groups_.get(), triangle_groups_.get()},
                            vertices_, triangles_, all_float_, normals_, reversed_, path_);
  io::write_mesh_data(path_, spooled, format_);
}

}  // namespace convect::core
