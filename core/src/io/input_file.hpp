#pragma once
// A file read through a buffer of bounded size: the common ground of the text and binary readers.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

namespace convect::core::io {

/// "line N" and "byte N", the locations of InputError.
std::string line_location(std::uint64_t line);
std::string byte_location(std::uint64_t offset);

/// A regular, non-empty file read sequentially. Only the bytes not yet consumed and asked for by
/// fill() are held in memory.
class InputFile {
 public:
  /// Opens `path`. Throws InputError when it cannot be opened, is not a regular file or is empty.
  explicit InputFile(std::string path);

  const std::string& path() const { return path_; }
  std::uint64_t size() const { return size_; }
  /// Bytes consumed so far.
  std::uint64_t offset() const { return offset_; }

  /// Makes at least `n` bytes available at data(), fewer only at the end of the file. Returns the
  /// number of bytes available. Throws InputError on a read error.
  std::size_t fill(std::size_t n);
  const char* data() const { return buffer_.data() + begin_; }
  std::size_t available() const { return end_ - begin_; }
  /// Drops the first `n` (<= available()) bytes.
  void consume(std::size_t n) {
    begin_ += n;
    offset_ += n;
  }
  /// Skips `n` bytes. Returns false, leaving the offset at the end of the file, when fewer remain.
  bool skip(std::uint64_t n);

 private:
  struct Closer {
    void operator()(std::FILE* f) const { std::fclose(f); }
  };
  [[noreturn]] void read_failed() const;

  std::string path_;
  std::unique_ptr<std::FILE, Closer> file_;
  std::uint64_t size_ = 0;
  std::uint64_t offset_ = 0;
  std::vector<char> buffer_;
  std::size_t begin_ = 0;
  std::size_t end_ = 0;
  bool at_end_ = false;
};

}  // namespace convect::core::io
