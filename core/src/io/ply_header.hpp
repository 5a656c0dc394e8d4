#pragma once
// The header of a PLY file, shared by the PLY point reader and the PLY mesh reader.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "io/text_scanner.hpp"

namespace convect::core::io {

enum class PlyEncoding { ascii, binary_little_endian, binary_big_endian };

/// The scalar types of PLY; every alias (char, int8, ...) maps to one of them.
enum class PlyType { int8, uint8, int16, uint16, int32, uint32, float32, float64 };

/// The size of `type` in bytes in binary files.
std::size_t ply_type_size(PlyType type);

struct PlyProperty {
  std::string name;
  PlyType type = PlyType::float32;         ///< the value type, or the item type of a list
  std::optional<PlyType> list_count_type;  ///< set for list properties
};

struct PlyElement {
  std::string name;
  std::uint64_t count = 0;
  std::vector<PlyProperty> properties;
  std::uint64_t header_line = 0;  ///< the line of its "element" declaration

  /// The index of the property called `name`, if any.
  std::optional<std::size_t> find(std::string_view name) const;
  /// True when no property is a list, so that every binary record has the same size.
  bool fixed_size() const;
};

struct PlyHeader {
  PlyEncoding encoding = PlyEncoding::ascii;
  std::vector<PlyElement> elements;
  std::uint64_t end_line = 0;  ///< the line of "end_header"

  /// The element called `name`, if any.
  const PlyElement* find(std::string_view name) const;
};

/// True for the first line of a PLY file ("ply").
bool is_ply_magic(std::string_view line);

/// Reads the header from the first line of `text` through "end_header", leaving the file at the
/// first byte of the body. Throws InputError at the offending line.
PlyHeader parse_ply_header(TextScanner& text);

}  // namespace convect::core::io
