#pragma once
// The records of a PLY body, read in file order from ascii or binary data.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "io/ply_header.hpp"
#include "io/text_scanner.hpp"

namespace convect::core::io {

/// Walks the elements of a PLY body one after the other and reads their records. Errors name the
/// line (ascii) or the byte offset of the record (binary).
class PlyBody {
 public:
  /// `text` must be positioned just after the header; both must outlive the body.
  PlyBody(TextScanner& text, const PlyHeader& header);

  /// Moves to the next element, skipping what is left of the current one (binary records of fixed
  /// size are skipped without being read). Returns nullptr after the last element; in ascii files
  /// only blank lines may follow it.
  const PlyElement* next_element();

  /// Chooses what read_record() keeps of the current element: the scalar properties `scalars`
  /// (property indices, stored in this order) and the items of the list property `list`.
  void select(const std::vector<std::size_t>& scalars, std::optional<std::size_t> list = std::nullopt);

  /// Reads the next record of the current element into `scalars` and `list` (as chosen by
  /// select()). Returns false when the element has no records left.
  bool read_record(double* scalars, std::vector<double>* list);

  /// The index, within its element, of the record last read.
  std::uint64_t record_index() const { return next_record_ - 1; }

  /// Throws InputError at the record last read ("line N" or "byte N").
  [[noreturn]] void fail(const std::string& problem) const;

 private:
  struct Field {
    std::size_t offset;
    PlyType type;
    std::size_t slot;
  };

  void read_ascii(double* scalars, std::vector<double>* list);
  void read_binary(double* scalars, std::vector<double>* list);
  double take(PlyType type);
  void skip_rest();
  /// Past the last element: nothing but blank lines (ascii) or nothing at all (binary) may follow.
  void check_trailing_data();
  [[noreturn]] void fail_truncated() const;

  TextScanner& text_;
  InputFile& file_;
  const PlyHeader& header_;
  bool binary_;
  bool swap_;
  std::size_t next_element_ = 0;
  const PlyElement* element_ = nullptr;
  bool finished_ = false;
  std::uint64_t next_record_ = 0;
  std::uint64_t record_start_ = 0;                 // byte offset of the record being read (binary)
  std::vector<std::optional<std::size_t>> slots_;  // per property of the element
  std::optional<std::size_t> list_;
  std::vector<Field> fields_;    // the selected scalars of a fixed-size binary record
  bool fixed_size_ = false;      // see PlyElement::fixed_size
  std::size_t record_size_ = 0;  // of a fixed-size binary record
};

}  // namespace convect::core::io
