#pragma once
// Helpers of the file I/O tests: a temporary folder, files written into it, byte builders for
// binary PLY, and checks of error messages.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <ostream>
#include <string>
#include <vector>

#include "convect/core/error.hpp"
#include "convect/core/point_reader.hpp"

namespace convect::core {

/// Lets GoogleTest print points in failure messages.
inline void PrintTo(const Vec3& v, std::ostream* os) { *os << "(" << v.x << ", " << v.y << ", " << v.z << ")"; }

}  // namespace convect::core

namespace convect::core::test {

/// A folder of its own under the system temporary folder, removed with its contents at the end.
class TempDir {
 public:
  TempDir() {
    static int counter = 0;
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string name = "convect_io_" + std::to_string(::getpid()) + "_" + std::to_string(counter++) + "_" +
                       (info != nullptr ? std::string(info->name()) : std::string("test"));
    std::replace(name.begin(), name.end(), '/', '_');
    path_ = std::filesystem::temp_directory_path() / name;
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  /// The path of `name` inside the folder.
  std::string file(const std::string& name) const { return (path_ / name).string(); }
  /// Writes `bytes` to `name` and returns its path.
  std::string write(const std::string& name, const std::string& bytes) const {
    const std::string path = file(name);
    std::ofstream(path, std::ios::binary) << bytes;
    return path;
  }
  /// The names of the entries of the folder, sorted.
  std::vector<std::string> entries() const {
    std::vector<std::string> names;
    for (const auto& entry : std::filesystem::directory_iterator(path_))
      names.push_back(entry.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
  }

 private:
  std::filesystem::path path_;
};

/// Bytes of a binary file in a given byte order.
class Bytes {
 public:
  explicit Bytes(bool big_endian) : big_endian_(big_endian) {}
  Bytes& text(const std::string& s) {
    data_ += s;
    return *this;
  }
  template <class T>
  Bytes& put(T value) {
    char bytes[sizeof(T)];
    std::memcpy(bytes, &value, sizeof(T));
    const bool host_big = __BYTE_ORDER__ == __ORDER_BIG_ENDIAN__;
    if (big_endian_ != host_big) std::reverse(bytes, bytes + sizeof(T));
    data_.append(bytes, sizeof(T));
    return *this;
  }
  const std::string& str() const { return data_; }
  std::size_t size() const { return data_.size(); }

 private:
  bool big_endian_;
  std::string data_;
};

/// The message of the InputError that `f` throws; a test failure when it throws anything else or
/// nothing.
template <class F>
std::string input_error(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected InputError, got: " << e.what();
    return {};
  }
  ADD_FAILURE() << "expected InputError, nothing thrown";
  return {};
}

/// Checks that `message` is "PATH: WHERE: ..." (or "PATH: ..." when `where` is empty) and
/// contains `problem`.
inline ::testing::AssertionResult error_is(const std::string& message, const std::string& path,
                                           const std::string& where, const std::string& problem) {
  const std::string prefix = path + ": " + (where.empty() ? "" : where + ": ");
  if (message.rfind(prefix, 0) != 0)
    return ::testing::AssertionFailure() << "'" << message << "' does not start with '" << prefix << "'";
  if (message.find(problem, prefix.size()) == std::string::npos)
    return ::testing::AssertionFailure() << "'" << message << "' does not mention '" << problem << "'";
  return ::testing::AssertionSuccess();
}

/// Reads `path` in batches of `max_points`, checking that every batch but the last is full and
/// that reading after the end gives 0 again.
inline PointBatch read_in_batches(const std::string& path, std::size_t max_points) {
  auto reader = open_point_reader(path);
  PointBatch all, batch;
  std::size_t last = max_points;
  while (const std::size_t n = reader->read(batch, max_points)) {
    EXPECT_EQ(last, max_points) << "a short batch came before the end";
    EXPECT_LE(n, max_points);
    EXPECT_EQ(batch.points.size(), n);
    EXPECT_EQ(batch.normals.size(), reader->has_normals() ? n : 0);
    last = n;
    all.points.insert(all.points.end(), batch.points.begin(), batch.points.end());
    all.normals.insert(all.normals.end(), batch.normals.begin(), batch.normals.end());
  }
  EXPECT_EQ(reader->read(batch, max_points), 0u);
  EXPECT_TRUE(batch.points.empty());
  return all;
}

}  // namespace convect::core::test
