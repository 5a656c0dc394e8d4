#pragma once
// Sorting 64-bit keys, with where each came from: how the sheet steps number the edges of
// millions of triangles (thin_parts.hpp). A hash table there took about a second per 2M triangles
// on the 1M shark scan, a cache miss per edge; a least-significant-digit radix sort reads and
// writes the keys in a few sequential passes instead.
#include <cstdint>
#include <vector>

namespace convect::core {

/// Sorts `keys` in increasing order, stably, and returns the permutation: sorted position p holds
/// what was at position order[p]. Eight bits a pass, a pass skipped where every key has the same
/// digit (edge keys of ids below 2^20: five passes of eight).
std::vector<std::uint32_t> sort_keys(std::vector<std::uint64_t>& keys);

}  // namespace convect::core
