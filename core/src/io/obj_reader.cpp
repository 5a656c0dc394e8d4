// OBJ points and meshes: "v x y z" vertex lines and "f" face lines; everything else is ignored.
#include <cstdint>
#include <string>

#include "convect/core/error.hpp"
#include "io/readers.hpp"
#include "io/text_scanner.hpp"

namespace convect::core::io {
namespace {

// Parses the values of a "v" line: x y z, then an optional w and colour, which are ignored.
Vec3 parse_vertex(const TextScanner& text, Tokens& tokens) {
  double v[3];
  std::string_view token;
  for (std::size_t i = 0; i < 3; ++i) {
    if (!tokens.next(token)) text.fail("too few values for 'v': expected 3, found " + std::to_string(i));
    v[i] = text.finite(token, "coordinate");
  }
  return {v[0], v[1], v[2]};
}

class ObjPointReader final : public PointReader {
 public:
  explicit ObjPointReader(InputFile file)
      : PointReader(file.path(), PointFormat::obj, file.size()), file_(std::move(file)), text_(file_) {}

  std::size_t read(PointBatch& batch, std::size_t max_points) override {
    start_batch(batch, max_points);
    std::string_view line, keyword;
    while (batch.points.size() < max_points && text_.next_data_line(line)) {
      Tokens tokens(line);
      if (tokens.next(keyword) && keyword == "v") batch.points.push_back(parse_vertex(text_, tokens));
    }
    return batch.points.size();
  }

  std::optional<std::uint64_t> declared_count() const override { return std::nullopt; }
  bool has_normals() const override { return false; }
  std::uint64_t bytes_read() const override { return file_.offset(); }

 private:
  InputFile file_;
  TextScanner text_;
};

// The highest vertex index used so far, checked once every vertex is known (faces may refer to
// vertices defined after them).
struct HighestIndex {
  std::uint64_t index = 0;
  std::uint64_t line = 0;
};

// Parses the corners of an "f" line ("v", "v/vt", "v/vt/vn" or "v//vn", from 1, or negative for
// relative to the last vertex) into 0-based indices.
void parse_face(const TextScanner& text, Tokens& tokens, std::uint64_t vertex_count,
                std::vector<std::uint32_t>& corners, HighestIndex& highest) {
  corners.clear();
  for (std::string_view token; tokens.next(token);) {
    const std::int64_t ref = text.integer(token.substr(0, token.find('/')));
    if (ref == 0) text.fail("vertex index 0 (OBJ indices start at 1)");
    const std::uint64_t back = 0 - static_cast<std::uint64_t>(ref);  // -ref, also for INT64_MIN
    if (ref < 0 && back > vertex_count)
      text.fail("vertex index " + std::to_string(ref) + " refers before the first vertex");
    const std::uint64_t index = ref < 0 ? vertex_count - back : static_cast<std::uint64_t>(ref - 1);
    if (index > UINT32_MAX) text.fail("vertex index " + std::to_string(ref) + " out of range");
    if (index >= highest.index) highest = {index, text.line_number()};
    corners.push_back(static_cast<std::uint32_t>(index));
  }
  if (corners.size() < 3) text.fail("face has " + std::to_string(corners.size()) + " vertices (at least 3 needed)");
}

}  // namespace

std::unique_ptr<PointReader> open_obj_points(InputFile file) {
  return std::make_unique<ObjPointReader>(std::move(file));
}

Mesh read_obj_mesh(InputFile file) {
  TextScanner text(file);
  Mesh mesh;
  HighestIndex highest;
  std::vector<std::uint32_t> corners;
  std::string_view line, keyword;
  while (text.next_data_line(line)) {
    Tokens tokens(line);
    tokens.next(keyword);
    if (keyword == "v") {
      mesh.vertices.push_back(parse_vertex(text, tokens));
    } else if (keyword == "f") {
      parse_face(text, tokens, mesh.vertices.size(), corners, highest);
      append_fan(corners, mesh.triangles);
    }
  }
  if (!mesh.triangles.empty() && highest.index >= mesh.vertices.size())
    throw InputError(file.path(), line_location(highest.line),
                     "vertex index " + std::to_string(highest.index + 1) + " out of range (" +
                         std::to_string(mesh.vertices.size()) + " vertices)");
  return mesh;
}

}  // namespace convect::core::io
