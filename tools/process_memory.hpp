#pragma once
// Resident memory of this process (Linux /proc/self/status VmRSS and VmHWM).
#include <cstdint>
#include <fstream>
#include <string>

namespace convect::tools {

/// The value in bytes of field `name` ("VmHWM:") of /proc/self/status, or 0 when unknown.
inline std::uint64_t status_bytes(const std::string& name) {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line))
    if (line.rfind(name, 0) == 0) return std::stoull(line.substr(name.size())) * 1024;
  return 0;
}

/// Peak resident set size in bytes, or 0 when unknown.
inline std::uint64_t peak_rss_bytes() { return status_bytes("VmHWM:"); }

/// Resident set size now, in bytes, or 0 when unknown.
inline std::uint64_t rss_bytes() { return status_bytes("VmRSS:"); }

}  // namespace convect::tools
