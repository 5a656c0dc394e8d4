// PLY points and meshes.
#include <cmath>
#include <optional>
#include <string>

#include "convect/core/error.hpp"
#include "io/ply_body.hpp"
#include "io/ply_header.hpp"
#include "io/readers.hpp"

namespace convect::core::io {
namespace {

/// Where the points are: the vertex element and its x y z (and nx ny nz) properties.
struct VertexLayout {
  const PlyElement* element = nullptr;
  std::vector<std::size_t> fields;  // x y z [nx ny nz]
  bool normals = false;
};

// The index of the scalar property `name` of `element`, if there is one.
std::optional<std::size_t> scalar_property(const PlyElement& element, const char* name, const std::string& path) {
  const auto index = element.find(name);
  if (index && element.properties[*index].list_count_type)
    throw InputError(path, line_location(element.header_line),
                     std::string("property '") + name + "' of element '" + element.name + "' is a list");
  return index;
}

VertexLayout vertex_layout(const PlyHeader& header, const std::string& path) {
  VertexLayout layout;
  layout.element = header.find("vertex");
  if (layout.element == nullptr) throw InputError(path, line_location(header.end_line), "no 'vertex' element");
  for (const char* name : {"x", "y", "z"}) {
    const auto index = scalar_property(*layout.element, name, path);
    if (!index)
      throw InputError(path, line_location(layout.element->header_line),
                       std::string("element 'vertex' has no property '") + name + "'");
    layout.fields.push_back(*index);
  }
  const auto nx = scalar_property(*layout.element, "nx", path);
  const auto ny = scalar_property(*layout.element, "ny", path);
  const auto nz = scalar_property(*layout.element, "nz", path);
  layout.normals = nx && ny && nz;
  if (layout.normals) layout.fields.insert(layout.fields.end(), {*nx, *ny, *nz});
  return layout;
}

// Reads the next vertex of the current element into `point` (and `normal`); false at its end.
bool read_vertex(PlyBody& body, bool normals, Vec3& point, Vec3& normal) {
  double v[6];
  if (!body.read_record(v, nullptr)) return false;
  for (int i = 0; i < (normals ? 6 : 3); ++i)
    if (!std::isfinite(v[i]))
      body.fail(std::string("NaN or infinite ") + (i < 3 ? "coordinate" : "normal") + " in vertex " +
                std::to_string(body.record_index()));
  point = {v[0], v[1], v[2]};
  if (normals) normal = {v[3], v[4], v[5]};
  return true;
}

class PlyPointReader final : public PointReader {
 public:
  explicit PlyPointReader(InputFile file)
      : PointReader(file.path(), PointFormat::ply, file.size()),
        file_(std::move(file)),
        text_(file_),
        header_(parse_ply_header(text_)),
        layout_(vertex_layout(header_, file_.path())),
        body_(text_, header_) {
    while (body_.next_element() != layout_.element) {
    }
    body_.select(layout_.fields);
  }

  std::size_t read(PointBatch& batch, std::size_t max_points) override {
    start_batch(batch, max_points);
    Vec3 point, normal;
    while (batch.points.size() < max_points && read_vertex(body_, layout_.normals, point, normal)) {
      batch.points.push_back(point);
      if (layout_.normals) batch.normals.push_back(normal);
    }
    // Once the vertices are read, the later elements are walked (fixed-size binary records
    // skipped unread) so that a file cut short in them is an error too, and after the last one
    // only blank lines may follow (ascii).
    if (batch.points.size() < max_points)
      while (body_.next_element() != nullptr) {
      }
    return batch.points.size();
  }

  std::optional<std::uint64_t> declared_count() const override { return layout_.element->count; }
  bool has_normals() const override { return layout_.normals; }
  std::uint64_t bytes_read() const override { return file_.offset(); }

 private:
  InputFile file_;
  TextScanner text_;
  PlyHeader header_;
  VertexLayout layout_;
  PlyBody body_;
};

// The vertex index list of the face element, if the file has faces.
std::optional<std::size_t> face_indices(const PlyElement* faces, const std::string& path) {
  if (faces == nullptr) return std::nullopt;
  for (const char* name : {"vertex_indices", "vertex_index"})
    if (const auto index = faces->find(name); index && faces->properties[*index].list_count_type) return index;
  throw InputError(path, line_location(faces->header_line), "element 'face' has no list property 'vertex_indices'");
}

// Checks the indices of the face last read and stores them in `corners`.
void face_corners(const PlyBody& body, const std::vector<double>& indices, std::uint64_t vertex_count,
                  std::vector<std::uint32_t>& corners) {
  const auto face = [&] { return "face " + std::to_string(body.record_index()); };
  if (indices.size() < 3)
    body.fail(face() + " has " + std::to_string(indices.size()) + " vertices (at least 3 needed)");
  corners.clear();
  for (const double index : indices) {
    if (!(index >= 0 && index < static_cast<double>(vertex_count) && index <= UINT32_MAX && index == std::floor(index)))
      body.fail(face() + ": vertex index " + format_number(index) + " out of range (" + std::to_string(vertex_count) +
                " vertices)");
    corners.push_back(static_cast<std::uint32_t>(index));
  }
}

}  // namespace

std::unique_ptr<PointReader> open_ply_points(InputFile file) {
  return std::make_unique<PlyPointReader>(std::move(file));
}

Mesh read_ply_mesh(InputFile file) {
  TextScanner text(file);
  const PlyHeader header = parse_ply_header(text);
  const VertexLayout layout = vertex_layout(header, file.path());
  const PlyElement* faces = header.find("face");
  const auto indices = face_indices(faces, file.path());
  Mesh mesh;
  PlyBody body(text, header);
  std::vector<double> list;
  std::vector<std::uint32_t> corners;
  while (const PlyElement* element = body.next_element()) {
    if (element == layout.element) {
      body.select(layout.fields);
      Vec3 point, normal;
      while (read_vertex(body, layout.normals, point, normal)) {
        mesh.vertices.push_back(point);
        if (layout.normals) mesh.normals.push_back(normal);
      }
    } else if (element == faces) {
      body.select({}, indices);
      while (body.read_record(nullptr, &list)) {
        face_corners(body, list, layout.element->count, corners);
        append_fan(corners, mesh.triangles);
      }
    }
  }
  return mesh;
}

}  // namespace convect::core::io
