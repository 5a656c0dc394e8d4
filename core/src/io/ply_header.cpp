#include "io/ply_header.hpp"

#include <array>
#include <utility>

namespace convect::core::io {
namespace {

std::optional<PlyType> parse_type(std::string_view name) {
  static constexpr std::array<std::pair<std::string_view, PlyType>, 16> kTypes{{
      {"char", PlyType::int8},
      {"int8", PlyType::int8},
      {"uchar", PlyType::uint8},
      {"uint8", PlyType::uint8},
      {"short", PlyType::int16},
      {"int16", PlyType::int16},
      {"ushort", PlyType::uint16},
      {"uint16", PlyType::uint16},
      {"int", PlyType::int32},
      {"int32", PlyType::int32},
      {"uint", PlyType::uint32},
      {"uint32", PlyType::uint32},
      {"float", PlyType::float32},
      {"float32", PlyType::float32},
      {"double", PlyType::float64},
      {"float64", PlyType::float64},
  }};
  for (const auto& [type_name, type] : kTypes)
    if (type_name == name) return type;
  return std::nullopt;
}

PlyType property_type(const TextScanner& text, std::string_view name) {
  const auto type = parse_type(name);
  if (!type) text.fail("unknown property type " + quote(name));
  return *type;
}

// The tokens of a header line after its keyword, exactly `n` of them.
template <std::size_t N>
std::array<std::string_view, N> arguments(const TextScanner& text, Tokens& tokens, const char* usage) {
  std::array<std::string_view, N> out;
  if (tokens.remaining() != N) {
    const std::string_view keyword(usage, std::string_view(usage).find(' '));
    text.fail("bad " + std::string(keyword) + " line: expected '" + usage + "'");
  }
  for (auto& token : out) tokens.next(token);
  return out;
}

void parse_format(const TextScanner& text, Tokens& tokens, PlyHeader& header) {
  const auto [encoding, version] =
      arguments<2>(text, tokens, "format ascii|binary_little_endian|binary_big_endian 1.0");
  if (encoding == "ascii")
    header.encoding = PlyEncoding::ascii;
  else if (encoding == "binary_little_endian")
    header.encoding = PlyEncoding::binary_little_endian;
  else if (encoding == "binary_big_endian")
    header.encoding = PlyEncoding::binary_big_endian;
  else
    text.fail("bad format line: unknown encoding " + quote(encoding));
  if (version != "1.0") text.fail("bad format line: unsupported version " + quote(version));
}

PlyProperty parse_property(const TextScanner& text, Tokens& tokens) {
  PlyProperty property;
  if (tokens.remaining() == 4) {
    const auto [list, count_type, item_type, name] =
        arguments<4>(text, tokens, "property list COUNT_TYPE ITEM_TYPE NAME");
    if (list != "list") text.fail("bad property line: expected 'property TYPE NAME' or 'property list ...'");
    property.list_count_type = property_type(text, count_type);
    if (*property.list_count_type == PlyType::float32 || *property.list_count_type == PlyType::float64)
      text.fail("list length type must be an integer type, not " + quote(count_type));
    property.type = property_type(text, item_type);
    property.name = name;
  } else {
    const auto [type, name] = arguments<2>(text, tokens, "property TYPE NAME");
    property.type = property_type(text, type);
    property.name = name;
  }
  return property;
}

}  // namespace

std::size_t ply_type_size(PlyType type) {
  switch (type) {
    case PlyType::int8:
    case PlyType::uint8:
      return 1;
    case PlyType::int16:
    case PlyType::uint16:
      return 2;
    case PlyType::int32:
    case PlyType::uint32:
    case PlyType::float32:
      return 4;
    case PlyType::float64:
      return 8;
  }
  return 0;
}

std::optional<std::size_t> PlyElement::find(std::string_view property_name) const {
  for (std::size_t i = 0; i < properties.size(); ++i)
    if (properties[i].name == property_name) return i;
  return std::nullopt;
}

bool PlyElement::fixed_size() const {
  for (const auto& property : properties)
    if (property.list_count_type) return false;
  return true;
}

const PlyElement* PlyHeader::find(std::string_view element_name) const {
  for (const auto& element : elements)
    if (element.name == element_name) return &element;
  return nullptr;
}

bool is_ply_magic(std::string_view line) {
  Tokens tokens(line);
  std::string_view word;
  return tokens.next(word) && word == "ply" && tokens.remaining() == 0;
}

PlyHeader parse_ply_header(TextScanner& text) {
  std::string_view line;
  if (!text.next_line(line) || !is_ply_magic(line)) text.fail("not a PLY file: the first line must be 'ply'");
  PlyHeader header;
  bool have_format = false;
  for (;;) {
    if (!text.next_line(line)) text.fail("header ends without 'end_header'");
    Tokens tokens(line);
    std::string_view keyword;
    if (!tokens.next(keyword) || keyword == "comment" || keyword == "obj_info") continue;
    if (keyword == "format") {
      if (have_format) text.fail("second format line");
      parse_format(text, tokens, header);
      have_format = true;
    } else if (keyword == "element") {
      const auto [name, count] = arguments<2>(text, tokens, "element NAME COUNT");
      if (header.find(std::string(name)) != nullptr) text.fail("second element '" + std::string(name) + "'");
      PlyElement element;
      element.name = name;
      element.count = text.count(count, "element count");
      element.header_line = text.line_number();
      header.elements.push_back(std::move(element));
    } else if (keyword == "property") {
      if (header.elements.empty()) text.fail("property before any element");
      header.elements.back().properties.push_back(parse_property(text, tokens));
    } else if (keyword == "end_header") {
      if (!have_format) text.fail("header has no format line");
      header.end_line = text.line_number();
      return header;
    } else {
      text.fail("unknown header keyword " + quote(keyword));
    }
  }
}

}  // namespace convect::core::io
