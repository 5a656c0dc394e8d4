#pragma once
// Command-line parsing shared by the tools: a cursor over argv and number parsing that names the
// flag at fault.
#include <charconv>
#include <cstdint>
#include <cmath>
#include <cstdio>
#include <new>
#include <stdexcept>
#include <string>

namespace convect::tools {

/// Thrown for a malformed command line; the message says which argument is wrong.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Runs a tool's work and returns its exit code; an exception becomes `error: ...` on stderr and
/// exit code 1.
template <class Work>
int run_reporting_errors(Work&& work) {
  try {
    return work();
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "error: out of memory\n");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
  }
  return 1;
}

/// `v` as a message shows it: 1 rather than 1.000000, 0.5 rather than 0.500000.
inline std::string plain_number(double v) {
  if (v == std::floor(v) && std::fabs(v) < 1e18) return std::to_string(static_cast<long long>(v));
  char digits[32];
  return std::string(digits, std::to_chars(digits, digits + sizeof digits, v).ptr);
}

/// `text` as a finite number, or UsageError naming `flag`.
inline double parse_number(const std::string& flag, const std::string& text) {
  double value = 0;
  const char* end = text.data() + text.size();
  auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (ec != std::errc() || ptr != end || !std::isfinite(value))
    throw UsageError(flag + " expects a number, got '" + text + "'");
  return value;
}

/// Walks argv: `next()` moves to the next argument, `value()` takes the one after it.
class Arguments {
 public:
  Arguments(int argc, char** argv) : argc_(argc), argv_(argv) {}
  bool next() { return ++i_ < argc_; }
  const std::string& current() {
    current_ = argv_[i_];
    return current_;
  }
  std::string value() {
    if (i_ + 1 >= argc_) throw UsageError(std::string(argv_[i_]) + " needs a value");
    return argv_[++i_];
  }
  /// The next value as a number >= min.
  double number(double min) {
    const std::string flag = argv_[i_];
    const double v = parse_number(flag, value());
    if (v < min) throw UsageError(flag + " must be at least " + plain_number(min));
    return v;
  }
  /// The next value as a whole number from min to max, exactly (digits) or as a number that is
  /// whole (1e6); `why` (if any) says where max comes from.
  std::uint64_t whole_number(std::uint64_t min, std::uint64_t max, const std::string& why = {}) {
    const std::string flag = argv_[i_];
    const std::string text = value();
    std::uint64_t n = 0;
    const char* end = text.data() + text.size();
    auto [ptr, ec] = std::from_chars(text.data(), end, n);
    if (ec != std::errc() || ptr != end) {
      const double v = parse_number(flag, text);
      if (v < 0 || v != std::floor(v)) throw UsageError(flag + " must be a whole number, got '" + text + "'");
      if (v >= 18446744073709551616.0) throw UsageError(flag + " must be at most " + std::to_string(max) + why);
      n = static_cast<std::uint64_t>(v);
    }
    if (n < min) throw UsageError(flag + " must be at least " + std::to_string(min));
    if (n > max) throw UsageError(flag + " must be at most " + std::to_string(max) + why);
    return n;
  }

 private:
  int argc_;
  char** argv_;
  int i_ = 0;
  std::string current_;
};

}  // namespace convect::tools
