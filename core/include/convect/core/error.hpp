#pragma once
// Error policy of Convect (every module follows it):
// - Failures caused by user data (files, points, parameters) throw a subclass of convect::core::Error
//   whose message names what went wrong and where (file and line or byte offset, point index).
// - Library code never calls abort, exit or assert on user data; internal invariants use CGAL's
//   own checks, which are off in Release.
// - Nothing is logged from inside the library: progress and messages go through callbacks the
//   caller provides (see progress.hpp).
#include <stdexcept>
#include <string>

namespace convect::core {

/// Base of every error that user data can cause.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A file that cannot be read or parsed. The message has the form "PATH: WHERE: PROBLEM", where
/// WHERE is "line N" for text or "byte N" for binary data (omitted when the file as a whole is at
/// fault, e.g. "unknown format").
class InputError : public Error {
 public:
  InputError(const std::string& path, const std::string& where, const std::string& problem)
      : Error(path + ": " + (where.empty() ? "" : where + ": ") + problem) {}
};

/// A file that cannot be written. No partial file is left under the final name.
class OutputError : public Error {
 public:
  OutputError(const std::string& path, const std::string& problem) : Error(path + ": " + problem) {}
};

/// Points or parameters the reconstruction cannot work with (e.g. fewer than four affinely
/// independent points, a negative pocket ratio).
class InvalidInput : public Error {
 public:
  using Error::Error;
};

}  // namespace convect::core
