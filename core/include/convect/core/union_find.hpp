#pragma once
// Disjoint sets over the indices 0..n-1 (path halving), for the components of triangles joined
// across their edges (thin sheets, bubbles, the parts of a bubble cut along a sheet).
#include <cstdint>
#include <numeric>
#include <vector>

namespace convect::core {

class UnionFind {
 public:
  explicit UnionFind(std::size_t n) : parent_(n) { std::iota(parent_.begin(), parent_.end(), 0u); }
  /// The representative of i's set.
  std::uint32_t root(std::uint32_t i) {
    while (parent_[i] != i) i = parent_[i] = parent_[parent_[i]];
    return i;
  }
  void join(std::uint32_t a, std::uint32_t b) { parent_[root(a)] = root(b); }

 private:
  std::vector<std::uint32_t> parent_;
};

}  // namespace convect::core
