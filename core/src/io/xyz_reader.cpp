// XYZ points: "x y z" or "x y z nx ny nz" per line, the same number of columns on every line.
#include <optional>
#include <string>

#include "io/readers.hpp"
#include "io/text_scanner.hpp"

namespace convect::core::io {
namespace {

class XyzPointReader final : public PointReader {
 public:
  explicit XyzPointReader(InputFile file)
      : PointReader(file.path(), PointFormat::xyz, file.size()), file_(std::move(file)), text_(file_) {
    // The first point tells whether the file has normals.
    Vec3 point, normal;
    if (next_point(point, normal)) pending_ = {point, normal};
  }

  std::size_t read(PointBatch& batch, std::size_t max_points) override {
    start_batch(batch, max_points);
    if (pending_) {
      append(batch, pending_->first, pending_->second);
      pending_.reset();
    }
    Vec3 point, normal;
    while (batch.points.size() < max_points && next_point(point, normal)) append(batch, point, normal);
    return batch.points.size();
  }

  std::optional<std::uint64_t> declared_count() const override { return std::nullopt; }
  bool has_normals() const override { return columns_ == 6; }
  std::uint64_t bytes_read() const override { return file_.offset(); }

 private:
  void append(PointBatch& batch, const Vec3& point, const Vec3& normal) const {
    batch.points.push_back(point);
    if (columns_ == 6) batch.normals.push_back(normal);
  }

  // Reads the next data line; false at the end of the file.
  bool next_point(Vec3& point, Vec3& normal) {
    std::string_view line;
    if (!text_.next_data_line(line)) return false;
    Tokens tokens(line);
    const std::size_t found = tokens.remaining();
    if (columns_ == 0) {
      if (found != 3 && found != 6)
        text_.fail("expected 3 or 6 values (x y z [nx ny nz]), found " + std::to_string(found));
      columns_ = found;
      first_line_ = text_.line_number();
    } else if (found != columns_) {
      text_.fail("expected " + std::to_string(columns_) + " values as on line " + std::to_string(first_line_) +
                 ", found " + std::to_string(found));
    }
    double v[6];
    std::string_view token;
    for (std::size_t i = 0; i < columns_; ++i) {
      tokens.next(token);
      v[i] = text_.finite(token, i < 3 ? "coordinate" : "normal");
    }
    point = {v[0], v[1], v[2]};
    if (columns_ == 6) normal = {v[3], v[4], v[5]};
    return true;
  }

  InputFile file_;
  TextScanner text_;
  std::size_t columns_ = 0;  // 3 or 6 once the first point is read
  std::uint64_t first_line_ = 0;
  std::optional<std::pair<Vec3, Vec3>> pending_;  // the first point, read by the constructor
};

}  // namespace

std::unique_ptr<PointReader> open_xyz_points(InputFile file) {
  return std::make_unique<XyzPointReader>(std::move(file));
}

}  // namespace convect::core::io
