#include "io/input_file.hpp"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <system_error>

#include "convect/core/error.hpp"

namespace convect::core::io {
namespace {

constexpr std::size_t kBufferSize = std::size_t{1} << 20;

}  // namespace

std::string line_location(std::uint64_t line) { return "line " + std::to_string(line); }

std::string byte_location(std::uint64_t offset) { return "byte " + std::to_string(offset); }

InputFile::InputFile(std::string path) : path_(std::move(path)) {
  std::error_code ec;
  const auto status = std::filesystem::status(path_, ec);
  if (ec) throw InputError(path_, "", "cannot open: " + ec.message());
  if (std::filesystem::is_directory(status)) throw InputError(path_, "", "cannot open: is a directory");
  if (!std::filesystem::is_regular_file(status)) throw InputError(path_, "", "cannot open: not a regular file");
  file_.reset(std::fopen(path_.c_str(), "rb"));
  if (!file_) throw InputError(path_, "", std::string("cannot open: ") + std::strerror(errno));
  size_ = std::filesystem::file_size(path_, ec);
  if (ec) throw InputError(path_, "", "cannot open: " + ec.message());
  if (size_ == 0) throw InputError(path_, "", "empty file");
  buffer_.resize(kBufferSize);
}

std::size_t InputFile::fill(std::size_t n) {
  if (available() >= n || at_end_) return available();
  if (begin_ > 0) {
    std::memmove(buffer_.data(), buffer_.data() + begin_, available());
    end_ -= begin_;
    begin_ = 0;
  }
  if (n > buffer_.size()) buffer_.resize(n);
  while (end_ < n && !at_end_) {
    const std::size_t got = std::fread(buffer_.data() + end_, 1, buffer_.size() - end_, file_.get());
    if (got == 0) {
      if (std::ferror(file_.get())) read_failed();
      at_end_ = true;
    }
    end_ += got;
  }
  return available();
}

bool InputFile::skip(std::uint64_t n) {
  if (n <= available()) {
    consume(static_cast<std::size_t>(n));
    return true;
  }
  n -= available();
  offset_ += available();
  begin_ = end_ = 0;
  const bool complete = offset_ <= size_ && n <= size_ - offset_;
  offset_ = complete ? offset_ + n : size_;
  if (fseeko(file_.get(), static_cast<off_t>(offset_), SEEK_SET) != 0) read_failed();
  at_end_ = !complete;
  return complete;
}

void InputFile::read_failed() const {
  throw InputError(path_, byte_location(offset_ + available()), std::string("read error: ") + std::strerror(errno));
}

}  // namespace convect::core::io
