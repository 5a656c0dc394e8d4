// OFF points and meshes: "OFF" or "NOFF" (normals), the counts, vertex lines, face lines.
#include <string>

#include "io/readers.hpp"
#include "io/text_scanner.hpp"

namespace convect::core::io {
namespace {

struct OffHeader {
  std::uint64_t vertices = 0;
  std::uint64_t faces = 0;
  bool normals = false;
};

// Reads the keyword line and the counts, which may follow the keyword on its line.
OffHeader read_off_header(TextScanner& text) {
  std::string_view line;
  if (!text.next_data_line(line)) text.fail("not an OFF file: no 'OFF' line");
  Tokens tokens(line);
  std::string_view word;
  tokens.next(word);
  OffHeader header;
  header.normals = word == "NOFF";
  if (word != "OFF" && word != "NOFF") {
    if (word.size() > 3 && word.substr(word.size() - 3) == "OFF") text.fail("unsupported OFF variant " + quote(word));
    text.fail("not an OFF file: expected 'OFF' or 'NOFF', found " + quote(word));
  }
  if (tokens.remaining() == 0) {
    if (!text.next_data_line(line)) text.fail("missing the counts line 'VERTICES FACES EDGES'");
    tokens = Tokens(line);
  }
  if (const std::size_t n = tokens.remaining(); n != 2 && n != 3)
    text.fail("bad counts line: expected 'VERTICES FACES EDGES', found " + std::to_string(n) + " values");
  tokens.next(word);
  if (word == "BINARY") text.fail("binary OFF is not supported");
  header.vertices = text.count(word, "vertex count");
  tokens.next(word);
  header.faces = text.count(word, "face count");
  if (tokens.next(word)) text.count(word, "edge count");
  return header;
}

// Reads vertex `index` (counting from 0) of the file.
void read_off_vertex(TextScanner& text, const OffHeader& header, std::uint64_t index, Vec3& point, Vec3& normal) {
  std::string_view line;
  if (!text.next_data_line(line)) text.fail_truncated(header.vertices, index, "vertices");
  Tokens tokens(line);
  const std::size_t expected = header.normals ? 6 : 3;
  if (const std::size_t found = tokens.remaining(); found != expected)
    text.fail(std::string(found > expected ? "too many" : "too few") + " values for vertex " + std::to_string(index) +
              ": expected " + std::to_string(expected) + ", found " + std::to_string(found));
  double v[6];
  std::string_view token;
  for (std::size_t i = 0; i < expected; ++i) {
    tokens.next(token);
    v[i] = text.finite(token, i < 3 ? "coordinate" : "normal");
  }
  point = {v[0], v[1], v[2]};
  if (header.normals) normal = {v[3], v[4], v[5]};
}

// Reads face `index` into `corners`; colours after the vertex indices are ignored.
void read_off_face(TextScanner& text, const OffHeader& header, std::uint64_t index,
                   std::vector<std::uint32_t>& corners) {
  std::string_view line;
  if (!text.next_data_line(line)) text.fail_truncated(header.faces, index, "faces");
  const auto face = [index] { return "face " + std::to_string(index); };
  Tokens tokens(line);
  std::string_view token;
  tokens.next(token);
  const std::uint64_t size = text.count(token, "face size");
  if (size < 3) text.fail(face() + " has " + std::to_string(size) + " vertices (at least 3 needed)");
  corners.clear();
  for (std::uint64_t k = 0; k < size; ++k) {
    if (!tokens.next(token))
      text.fail("too few values for " + face() + ": expected " + std::to_string(size) + " vertex indices");
    const std::int64_t vertex = text.integer(token);
    if (vertex < 0 || static_cast<std::uint64_t>(vertex) >= header.vertices || vertex > INT64_C(0xffffffff))
      text.fail(face() + ": vertex index " + std::to_string(vertex) + " out of range (" +
                std::to_string(header.vertices) + " vertices)");
    corners.push_back(static_cast<std::uint32_t>(vertex));
  }
}

class OffPointReader final : public PointReader {
 public:
  explicit OffPointReader(InputFile file)
      : PointReader(file.path(), PointFormat::off, file.size()),
        file_(std::move(file)),
        text_(file_),
        header_(read_off_header(text_)) {}

  std::size_t read(PointBatch& batch, std::size_t max_points) override {
    start_batch(batch, max_points);
    Vec3 point, normal;
    while (batch.points.size() < max_points && next_ < header_.vertices) {
      read_off_vertex(text_, header_, next_++, point, normal);
      batch.points.push_back(point);
      if (header_.normals) batch.normals.push_back(normal);
    }
    // Once the vertices are read, the face lines are checked as read_off_mesh reads them: a
    // file cut short or garbled after its vertices is an error too.
    if (batch.points.size() < max_points && !faces_checked_) {
      std::vector<std::uint32_t> corners;
      for (std::uint64_t i = 0; i < header_.faces; ++i) read_off_face(text_, header_, i, corners);
      faces_checked_ = true;
    }
    return batch.points.size();
  }

  std::optional<std::uint64_t> declared_count() const override { return header_.vertices; }
  bool has_normals() const override { return header_.normals; }
  std::uint64_t bytes_read() const override { return file_.offset(); }

 private:
  InputFile file_;
  TextScanner text_;
  OffHeader header_;
  std::uint64_t next_ = 0;  // the index of the next vertex
  bool faces_checked_ = false;
};

}  // namespace

std::unique_ptr<PointReader> open_off_points(InputFile file) {
  return std::make_unique<OffPointReader>(std::move(file));
}

Mesh read_off_mesh(InputFile file) {
  TextScanner text(file);
  const OffHeader header = read_off_header(text);
  Mesh mesh;
  Vec3 point, normal;
  for (std::uint64_t i = 0; i < header.vertices; ++i) {
    read_off_vertex(text, header, i, point, normal);
    mesh.vertices.push_back(point);
    if (header.normals) mesh.normals.push_back(normal);
  }
  std::vector<std::uint32_t> corners;
  for (std::uint64_t i = 0; i < header.faces; ++i) {
    read_off_face(text, header, i, corners);
    append_fan(corners, mesh.triangles);
  }
  return mesh;
}

}  // namespace convect::core::io
