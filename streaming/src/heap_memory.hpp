#pragma once
// The engine's view of the C heap (glibc's; nothing elsewhere): what it holds, and handing back
// what was freed. The eviction rebuild reads its stages with these (StreamStats::RebuildHeap).
#include <cstdint>

namespace convect::streaming {

/// Gives the memory freed so far back to the system (glibc's malloc_trim; nothing elsewhere), so
/// that a later peak does not add to an earlier one.
void return_free_memory();
/// The heap in use now, in bytes (glibc's mallinfo2: blocks in use and blocks mapped apart; 0
/// elsewhere).
std::uint64_t heap_in_use();

}  // namespace convect::streaming
