#include "convect/core/scratch_file.hpp"

#include <cerrno>
#include <cstring>

#include "convect/core/error.hpp"

namespace convect::core {

std::FILE* open_scratch_file(const std::string& path, const std::string& for_output) {
  std::FILE* f = std::fopen(path.c_str(), "w+b");
  if (f == nullptr) throw OutputError(for_output, "cannot create " + path + ": " + std::strerror(errno));
  if (std::remove(path.c_str()) != 0) {
    const int error = errno;
    std::fclose(f);
    throw OutputError(for_output, "cannot unlink the temporary file " + path + ": " + std::strerror(error));
  }
  return f;
}

}  // namespace convect::core
