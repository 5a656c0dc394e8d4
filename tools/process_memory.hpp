#pragma once
// Peak resident memory of this process (Linux /proc/self/status VmHWM).
#include <cstdint>
#include <fstream>
#include <string>

namespace convect::tools {

/// Peak resident set size in bytes, or 0 when unknown.
inline std::uint64_t peak_rss_bytes() {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line))
    if (line.rfind("VmHWM:", 0) == 0) return std::stoull(line.substr(6)) * 1024;
  return 0;
}

}  // namespace convect::tools
