#include "io/text_scanner.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <cstring>

#include "convect/core/error.hpp"

namespace convect::core::io {
namespace {

// Longer lines mean the file is not the text it claims to be.
constexpr std::size_t kMaxLineLength = std::size_t{16} << 20;

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

std::string_view strip_comment(std::string_view line) {
  const auto hash = line.find('#');
  return hash == std::string_view::npos ? line : line.substr(0, hash);
}

}  // namespace

bool is_blank(std::string_view line) {
  for (char c : line)
    if (!is_space(c)) return false;
  return true;
}

std::optional<double> parse_double(std::string_view token) {
  if (token.size() > 1 && token[0] == '+' && token[1] != '-') token.remove_prefix(1);
  double value = 0;
  const char* end = token.data() + token.size();
  const auto [ptr, ec] = std::from_chars(token.data(), end, value);
  if (ptr != end || token.empty()) return std::nullopt;
  if (ec == std::errc::result_out_of_range) {
    // from_chars leaves the value alone on overflow and underflow; strtod gives +-inf or the
    // nearest subnormal.
    const std::string copy(token);
    return std::strtod(copy.c_str(), nullptr);
  }
  if (ec != std::errc()) return std::nullopt;
  return value;
}

std::optional<std::int64_t> parse_integer(std::string_view token) {
  if (token.size() > 1 && token[0] == '+' && token[1] != '-') token.remove_prefix(1);
  std::int64_t value = 0;
  const char* end = token.data() + token.size();
  const auto [ptr, ec] = std::from_chars(token.data(), end, value);
  if (ec != std::errc() || ptr != end || token.empty()) return std::nullopt;
  return value;
}

std::string format_number(double value) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, result.ptr);
}

std::string quote(std::string_view token) {
  constexpr std::size_t kMax = 40;
  std::string out = "'";
  for (std::size_t i = 0; i < token.size() && i < kMax; ++i) {
    const unsigned char c = static_cast<unsigned char>(token[i]);
    out += (c >= 0x20 && c < 0x7f) ? static_cast<char>(c) : '?';
  }
  if (token.size() > kMax) out += "...";
  return out + "'";
}

bool Tokens::next(std::string_view& token) {
  std::size_t i = 0;
  while (i < rest_.size() && is_space(rest_[i])) ++i;
  std::size_t j = i;
  while (j < rest_.size() && !is_space(rest_[j])) ++j;
  token = rest_.substr(i, j - i);
  rest_.remove_prefix(j);
  return !token.empty();
}

std::size_t Tokens::remaining() const {
  Tokens copy = *this;
  std::size_t n = 0;
  for (std::string_view token; copy.next(token);) ++n;
  return n;
}

bool TextScanner::next_line(std::string_view& line) {
  std::size_t scanned = 0;
  for (;;) {
    const char* data = file_.data();
    const std::size_t available = file_.available();
    const void* newline = std::memchr(data + scanned, '\n', available - scanned);
    if (newline != nullptr) {
      const auto length = static_cast<std::size_t>(static_cast<const char*>(newline) - data);
      line = std::string_view(data, length);
      file_.consume(length + 1);
      break;
    }
    if (available > kMaxLineLength) {
      ++line_;
      fail("line longer than " + std::to_string(kMaxLineLength >> 20) + " MiB (not a text file?)");
    }
    scanned = available;
    const std::size_t wanted = available + std::max<std::size_t>(available, 1 << 16);
    if (file_.fill(wanted) == available) {  // end of file
      if (available == 0) return false;
      line = std::string_view(file_.data(), available);
      file_.consume(available);
      break;
    }
  }
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  ++line_;
  return true;
}

bool TextScanner::next_data_line(std::string_view& line) {
  while (next_line(line)) {
    line = strip_comment(line);
    if (!is_blank(line)) return true;
  }
  return false;
}

void TextScanner::fail(const std::string& problem) const {
  throw InputError(file_.path(), line_location(line_), problem);
}

void TextScanner::fail_truncated(std::uint64_t expected, std::uint64_t found, const std::string& what) const {
  throw InputError(
      file_.path(), line_location(line_ + 1),
      "truncated: expected " + std::to_string(expected) + " " + what + ", file ends after " + std::to_string(found));
}

double TextScanner::number(std::string_view token) const {
  const auto value = parse_double(token);
  if (!value) fail("not a number: " + quote(token));
  return *value;
}

double TextScanner::finite(std::string_view token, const char* what) const {
  const double value = number(token);
  if (!std::isfinite(value)) fail(std::string("NaN or infinite ") + what + ": " + quote(token));
  return value;
}

std::int64_t TextScanner::integer(std::string_view token) const {
  const auto value = parse_integer(token);
  if (!value) fail("not an integer: " + quote(token));
  return *value;
}

std::uint64_t TextScanner::count(std::string_view token, const char* what) const {
  const auto value = parse_integer(token);
  if (!value || *value < 0) fail(std::string("bad ") + what + ": " + quote(token));
  return static_cast<std::uint64_t>(*value);
}

}  // namespace convect::core::io
