#include "convect/core/scratch_file.hpp"

#include <fcntl.h>
#include <stdlib.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <vector>

#include "convect/core/error.hpp"

namespace convect::core {

ScratchFile open_scratch_file(const std::string& prefix, const std::string& for_output) {
  std::vector<char> name(prefix.begin(), prefix.end());
  for (char c : std::string("XXXXXX")) name.push_back(c);
  name.push_back('\0');
  const int fd = ::mkostemp(name.data(), O_CLOEXEC);
  if (fd < 0) throw OutputError(for_output, "cannot create " + prefix + "XXXXXX: " + std::strerror(errno));
  if (::unlink(name.data()) != 0) {
    const int error = errno;
    ::close(fd);
    throw OutputError(for_output, std::string("cannot unlink the temporary file ") + name.data() + ": " +
                                      std::strerror(error));
  }
  ScratchFile file(::fdopen(fd, "w+b"), &std::fclose);
  if (!file) {
    const int error = errno;
    ::close(fd);
    throw OutputError(for_output, std::string("cannot open the temporary file: ") + std::strerror(error));
  }
  return file;
}

}  // namespace convect::core
