#pragma once
// Resident memory of this process (Linux /proc/self/status VmRSS and VmHWM), and how its heap
// keeps what it frees.
#include <malloc.h>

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

/// Keeps freed blocks of up to 32 MiB in the heap for reuse instead of returning them to the
/// system: the stream's eviction rebuilds free and allocate the triangulation's cell blocks
/// (CGAL's Compact_container, megabytes each) again and again, and each block mapped anew is
/// faulted in page by page (the 1M triceratops stream in 50k slices: 40 s instead of 45 s, the
/// same peak RSS; README "Throughput").
inline void keep_freed_blocks() {
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
  mallopt(M_TOP_PAD, 64 << 20);
}

}  // namespace convect::tools
