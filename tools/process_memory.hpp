#pragma once
// Resident memory of this process (Linux /proc/self/status VmRSS and VmHWM), and huge pages for
// its heap.
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <string>

#ifdef __linux__
#include <sys/mman.h>
#endif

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

/// Asks the kernel for transparent huge pages (madvise MADV_HUGEPAGE) on the next `bytes` of the
/// heap: a block that large is taken, marked and given back, to be carved by the allocations
/// that follow. For a heap that keeps what it frees (glibc with M_MMAP_MAX 0 and a trim threshold
/// above `bytes`); untouched, the room costs no memory. This VM faults a new 4 KB page in about
/// 11 us: a 1M-point in-core run faulted 157,000 of them. Returns false where nothing was marked
/// (no room, or not Linux); the kernel may still decline (its THP setting "never").
inline bool ask_huge_pages(std::size_t bytes) {
#ifdef __linux__
  constexpr std::uintptr_t kHuge = std::uintptr_t{1} << 21;
  void* block = std::malloc(bytes);
  if (block == nullptr) return false;
  const std::uintptr_t from = (reinterpret_cast<std::uintptr_t>(block) + kHuge - 1) & ~(kHuge - 1);
  const std::uintptr_t to = (reinterpret_cast<std::uintptr_t>(block) + bytes) & ~(kHuge - 1);
  const bool marked = to > from && madvise(reinterpret_cast<void*>(from), to - from, MADV_HUGEPAGE) == 0;
  std::free(block);
  return marked;
#else
  (void)bytes;
  return false;
#endif
}

}  // namespace convect::tools
