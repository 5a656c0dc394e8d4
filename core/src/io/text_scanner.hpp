#pragma once
// Line-by-line reading and number parsing shared by the text formats (XYZ, OFF, OBJ, ascii PLY).
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "io/input_file.hpp"

namespace convect::core::io {

/// Parses a whole token as a double (std::from_chars; a leading '+' is accepted). NaN and
/// infinities parse; nullopt when the token is not entirely a number.
std::optional<double> parse_double(std::string_view token);

/// Parses a whole token as a decimal integer; nullopt when it is not one or does not fit.
std::optional<std::int64_t> parse_integer(std::string_view token);

/// The shortest text that reads back as `value` (std::to_chars), for messages and output.
std::string format_number(double value);

/// True when `line` holds only whitespace.
bool is_blank(std::string_view line);

/// `token` in quotes for messages, shortened and with unprintable bytes replaced.
std::string quote(std::string_view token);

/// The whitespace-separated tokens of a line.
class Tokens {
 public:
  explicit Tokens(std::string_view line) : rest_(line) {}
  /// Stores the next token in `token`; false when there is none left.
  bool next(std::string_view& token);
  /// The number of tokens not yet returned.
  std::size_t remaining() const;

 private:
  std::string_view rest_;
};

/// Reads the lines of a text file (or of the text part of one) and reports errors at them.
class TextScanner {
 public:
  explicit TextScanner(InputFile& file) : file_(file) {}

  /// Stores the next line, without its "\n" or "\r\n", in `line`; the view is valid until the
  /// next call. Returns false at the end of the file.
  bool next_line(std::string_view& line);
  /// Like next_line, with '#' comments removed and blank lines skipped.
  bool next_data_line(std::string_view& line);

  /// The number (from 1) of the line last returned.
  std::uint64_t line_number() const { return line_; }
  InputFile& file() { return file_; }

  /// Throws InputError("PATH: line N: problem") for the line last returned.
  [[noreturn]] void fail(const std::string& problem) const;
  /// Throws InputError at the line after the last one: "truncated: expected N <what>, file ends
  /// after M".
  [[noreturn]] void fail_truncated(std::uint64_t expected, std::uint64_t found, const std::string& what) const;

  /// `token` as a number; "not a number: 'token'" otherwise.
  double number(std::string_view token) const;
  /// `token` as a finite number; `what` names it in "NaN or infinite <what>: 'token'".
  double finite(std::string_view token, const char* what) const;
  /// `token` as an integer; "not an integer: 'token'" otherwise.
  std::int64_t integer(std::string_view token) const;
  /// `token` as an integer >= 0; `what` names it in "bad <what>: 'token'".
  std::uint64_t count(std::string_view token, const char* what) const;

 private:
  InputFile& file_;
  std::uint64_t line_ = 0;
};

}  // namespace convect::core::io
