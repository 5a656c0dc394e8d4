// write_mesh: PLY (binary little endian or ascii), OFF, OBJ and XYZ through a temporary file.
#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cfloat>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

#include "convect/core/error.hpp"
#include "convect/core/mesh_io.hpp"
#include "io/file_names.hpp"
#include "io/mesh_data.hpp"

namespace convect::core {
namespace {

constexpr bool kHostBigEndian = __BYTE_ORDER__ == __ORDER_BIG_ENDIAN__;
constexpr std::size_t kBufferSize = std::size_t{1} << 20;

// A file written next to `path` and renamed to `path` by commit(); `path` is untouched until
// then. Where the system allows it (Linux with O_TMPFILE on the output's file system, and /proc
// to name the file) it has no name until commit() links it under a temporary name just before
// the rename, so a process killed while writing leaves nothing; elsewhere it is written under
// that name, which the destructor removes when commit() was not reached.
class OutputFile {
 public:
  explicit OutputFile(std::string path) : path_(std::move(path)) {
    temp_path_ = fresh_temp_path();
#ifdef O_TMPFILE
    const std::filesystem::path folder = std::filesystem::path(path_).parent_path();
    const int fd = ::access("/proc/self/fd", F_OK) == 0
                       ? ::open(folder.empty() ? "." : folder.c_str(), O_TMPFILE | O_WRONLY | O_CLOEXEC, 0666)
                       : -1;
    if (fd >= 0 && (file_ = ::fdopen(fd, "wb")) == nullptr) ::close(fd);
#endif
    if (file_ == nullptr) {
      file_ = std::fopen(temp_path_.c_str(), "wb");
      if (file_ == nullptr) fail("cannot create " + temp_path_);
      named_ = true;
    }
    buffer_.reserve(kBufferSize);
  }
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;
  ~OutputFile() {
    if (file_ != nullptr) std::fclose(file_);
    if (named_ && !committed_) std::remove(temp_path_.c_str());
  }

  void text(std::string_view s) {
    buffer_.insert(buffer_.end(), s.begin(), s.end());
    if (buffer_.size() >= kBufferSize) flush();
  }
  void number(double value) {
    char digits[32];
    text(std::string_view(digits, std::to_chars(digits, digits + sizeof digits, value).ptr - digits));
  }
  void number(float value) {
    char digits[32];
    text(std::string_view(digits, std::to_chars(digits, digits + sizeof digits, value).ptr - digits));
  }
  void number(std::uint64_t value) {
    char digits[32];
    text(std::string_view(digits, std::to_chars(digits, digits + sizeof digits, value).ptr - digits));
  }
  /// Appends `value` in little-endian byte order.
  template <class T>
  void little_endian(T value) {
    char bytes[sizeof(T)];
    std::memcpy(bytes, &value, sizeof(T));
    if (kHostBigEndian) std::reverse(bytes, bytes + sizeof(T));
    text(std::string_view(bytes, sizeof(T)));
  }

  void commit() {
    flush();
#ifdef O_TMPFILE
    if (!named_) {
      if (std::fflush(file_) != 0) fail("cannot write " + temp_path_);
      // A name left by a killed run of a process with the same id is skipped, not replaced.
      const std::string self = "/proc/self/fd/" + std::to_string(::fileno(file_));
      int linked = -1;
      for (int attempt = 0; attempt < 100 && linked != 0; ++attempt) {
        if (attempt > 0) temp_path_ = fresh_temp_path();
        linked = ::linkat(AT_FDCWD, self.c_str(), AT_FDCWD, temp_path_.c_str(), AT_SYMLINK_FOLLOW);
        if (linked != 0 && errno != EEXIST) break;
      }
      if (linked != 0) fail("cannot link the finished file as " + temp_path_);
      named_ = true;
    }
#endif
    const int closed = std::fclose(file_);
    file_ = nullptr;
    if (closed != 0) fail("cannot write " + temp_path_);
    std::error_code ec;
    std::filesystem::rename(temp_path_, path_, ec);
    if (ec) throw OutputError(path_, "cannot rename " + temp_path_ + ": " + ec.message());
    committed_ = true;
  }

 private:
  void flush() {
    if (std::fwrite(buffer_.data(), 1, buffer_.size(), file_) != buffer_.size()) fail("cannot write " + temp_path_);
    buffer_.clear();
  }
  std::string fresh_temp_path() const {
    static std::atomic<unsigned> counter{0};
    return path_ + ".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(counter++);
  }
  [[noreturn]] void fail(const std::string& what) const {
    throw OutputError(path_, what + ": " + std::strerror(errno));
  }

  std::string path_;
  std::string temp_path_;
  std::FILE* file_ = nullptr;
  std::vector<char> buffer_;
  bool named_ = false;  // temp_path_ names the file
  bool committed_ = false;
};

// Rejects meshes that no reader could read back: the caller's mistake, not the file's.
void check_mesh(const Mesh& mesh) {
  if (!mesh.normals.empty() && mesh.normals.size() != mesh.vertices.size())
    throw std::invalid_argument("write_mesh: " + std::to_string(mesh.normals.size()) + " normals for " +
                                std::to_string(mesh.vertices.size()) + " vertices");
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    const Vec3& p = mesh.vertices[i];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
      throw std::invalid_argument("write_mesh: vertex " + std::to_string(i) + " is not finite");
  }
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i)
    for (const std::uint32_t v : mesh.triangles[i])
      if (v >= mesh.vertices.size())
        throw std::invalid_argument("write_mesh: triangle " + std::to_string(i) + " has vertex index " +
                                    std::to_string(v) + ", but there are " + std::to_string(mesh.vertices.size()) +
                                    " vertices");
}

// "x y z[ nx ny nz]": coordinates exactly, normals as floats.
void write_text_vertex(OutputFile& out, const Vec3& p, const Vec3* normal) {
  out.number(p.x);
  out.text(" ");
  out.number(p.y);
  out.text(" ");
  out.number(p.z);
  if (normal != nullptr) {
    for (const double c : {normal->x, normal->y, normal->z}) {
      out.text(" ");
      out.number(static_cast<float>(c));
    }
  }
  out.text("\n");
}

// "3 a b c", the face lines of ascii PLY and OFF.
void write_text_triangle(OutputFile& out, const Triangle& t) {
  out.text("3");
  for (const std::uint32_t v : t) {
    out.text(" ");
    out.number(std::uint64_t{v});
  }
  out.text("\n");
}

void write_binary_vertex(OutputFile& out, const Vec3& p, const Vec3* normal, bool as_float) {
  for (const double c : {p.x, p.y, p.z}) {
    if (as_float)
      out.little_endian(static_cast<float>(c));
    else
      out.little_endian(c);
  }
  if (normal != nullptr)
    for (const double c : {normal->x, normal->y, normal->z}) out.little_endian(static_cast<float>(c));
}

void write_binary_triangle(OutputFile& out, const Triangle& t) {
  out.little_endian(std::uint8_t{3});
  for (const std::uint32_t v : t) out.little_endian(static_cast<std::int32_t>(v));
}

void write_ply(OutputFile& out, const io::MeshData& mesh, bool binary) {
  if (mesh.vertex_count() > static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max()))
    throw std::invalid_argument("write_mesh: too many vertices for PLY int indices");
  const bool as_float = mesh.all_float();
  out.text(binary ? "ply\nformat binary_little_endian 1.0\n" : "ply\nformat ascii 1.0\n");
  out.text("comment written by Convect\nelement vertex ");
  out.number(std::uint64_t{mesh.vertex_count()});
  out.text(as_float ? "\nproperty float x\nproperty float y\nproperty float z\n"
                    : "\nproperty double x\nproperty double y\nproperty double z\n");
  if (mesh.has_normals()) out.text("property float nx\nproperty float ny\nproperty float nz\n");
  out.text("element face ");
  out.number(std::uint64_t{mesh.triangle_count()});
  out.text("\nproperty list uchar int vertex_indices\nend_header\n");
  mesh.vertices([&](const Vec3& p, const Vec3* n) {
    if (binary)
      write_binary_vertex(out, p, n, as_float);
    else
      write_text_vertex(out, p, n);
  });
  mesh.triangles([&](const Triangle& t) {
    if (binary)
      write_binary_triangle(out, t);
    else
      write_text_triangle(out, t);
  });
}

void write_off(OutputFile& out, const io::MeshData& mesh) {
  out.text(mesh.has_normals() ? "NOFF\n" : "OFF\n");
  out.number(std::uint64_t{mesh.vertex_count()});
  out.text(" ");
  out.number(std::uint64_t{mesh.triangle_count()});
  out.text(" 0\n");
  mesh.vertices([&](const Vec3& p, const Vec3* n) { write_text_vertex(out, p, n); });
  mesh.triangles([&](const Triangle& t) { write_text_triangle(out, t); });
}

// Normals become "vn" lines, and faces "f a//a b//b c//c".
void write_obj(OutputFile& out, const io::MeshData& mesh) {
  const bool normals = mesh.has_normals();
  out.text("# written by Convect\n");
  mesh.vertices([&](const Vec3& p, const Vec3* n) {
    out.text("v");
    for (const double c : {p.x, p.y, p.z}) {
      out.text(" ");
      out.number(c);
    }
    out.text("\n");
    if (n == nullptr) return;
    out.text("vn");
    for (const double c : {n->x, n->y, n->z}) {
      out.text(" ");
      out.number(static_cast<float>(c));
    }
    out.text("\n");
  });
  mesh.triangles([&](const Triangle& t) {
    out.text("f");
    for (const std::uint32_t v : t) {
      out.text(" ");
      out.number(std::uint64_t{v} + 1);
      if (normals) {
        out.text("//");
        out.number(std::uint64_t{v} + 1);
      }
    }
    out.text("\n");
  });
}

/// A Mesh in memory as MeshData.
class InMemoryMesh : public io::MeshData {
 public:
  explicit InMemoryMesh(const Mesh& mesh) : mesh_(mesh) {}
  std::size_t vertex_count() const override { return mesh_.vertices.size(); }
  std::size_t triangle_count() const override { return mesh_.triangles.size(); }
  bool has_normals() const override { return !mesh_.normals.empty(); }
  bool all_float() const override {
    return std::all_of(mesh_.vertices.begin(), mesh_.vertices.end(), [](const Vec3& p) { return io::is_float(p); });
  }
  void vertices(const VertexVisitor& visit) const override {
    for (std::size_t i = 0; i < mesh_.vertices.size(); ++i)
      visit(mesh_.vertices[i], mesh_.normals.empty() ? nullptr : &mesh_.normals[i]);
  }
  void triangles(const TriangleVisitor& visit) const override {
    for (const Triangle& t : mesh_.triangles) visit(t);
  }

 private:
  const Mesh& mesh_;
};

}  // namespace

MeshFormat mesh_format_for_path(const std::string& path) {
  const std::string extension = io::lowercase_extension(path);
  if (extension == ".ply") return MeshFormat::ply_binary;
  if (extension == ".off") return MeshFormat::off;
  if (extension == ".obj") return MeshFormat::obj;
  throw OutputError(path, "unknown mesh format (expected a .ply, .off or .obj file name)");
}

std::optional<MeshFormat> parse_mesh_format(const std::string& name) {
  if (name == "ply") return MeshFormat::ply_binary;
  if (name == "ply-ascii") return MeshFormat::ply_ascii;
  if (name == "off") return MeshFormat::off;
  if (name == "obj") return MeshFormat::obj;
  return std::nullopt;
}

namespace io {

bool is_float(const Vec3& p) {
  auto exact = [](double v) { return std::fabs(v) <= FLT_MAX && static_cast<double>(static_cast<float>(v)) == v; };
  return exact(p.x) && exact(p.y) && exact(p.z);
}

void write_mesh_data(const std::string& path, const MeshData& mesh, MeshFormat format) {
  if (format == MeshFormat::xyz && mesh.triangle_count() > 0)
    throw std::invalid_argument("write_mesh: an xyz file holds no triangles");
  OutputFile out(path);
  switch (format) {
    case MeshFormat::ply_binary:
    case MeshFormat::ply_ascii:
      write_ply(out, mesh, format == MeshFormat::ply_binary);
      break;
    case MeshFormat::off:
      write_off(out, mesh);
      break;
    case MeshFormat::obj:
      write_obj(out, mesh);
      break;
    case MeshFormat::xyz:
      mesh.vertices([&](const Vec3& p, const Vec3* n) { write_text_vertex(out, p, n); });
      break;
  }
  out.commit();
}

}  // namespace io

void write_mesh(const std::string& path, const Mesh& mesh, MeshFormat format) {
  check_mesh(mesh);
  io::write_mesh_data(path, InMemoryMesh(mesh), format);
}

}  // namespace convect::core
