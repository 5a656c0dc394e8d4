#pragma once
// A set of cells for one small search at a time (Convection's half-ball search): a flat
// open-addressing table kept from search to search, emptied in constant time by a generation
// count. A node-based set cost an allocation per cell and about 30% of the 1M terrain stream's
// convection (thirty-third session); a large table is given back after its search (release()).
#include <cstdint>
#include <vector>

#include "convect/core/delaunay.hpp"

namespace convect::core {

class CellSet {
 public:
  /// The table size release() keeps; a search's other scratch may keep as much.
  static constexpr std::size_t kKept = 1u << 14;

  CellSet() : slots_(kLeast) {}

  /// Empties the set.
  void clear() {
    size_ = 0;
    if (++generation_ != 0) return;
    for (Slot& s : slots_) s.generation = 0;  // wrapped around: forget every stamp
    generation_ = 1;
  }

  /// Empties the set and, when a large search grew it, gives its table back (a sliver facet's
  /// half-ball search can visit a million cells; its table would stay for every later search).
  void release() {
    if (slots_.size() <= kKept) return clear();
    std::vector<Slot>(kLeast).swap(slots_);
    generation_ = 1;
    size_ = 0;
  }

  /// Inserts c; false when it was in the set already.
  bool insert(Cell_handle c) {
    const void* cell = &*c;
    const std::size_t mask = slots_.size() - 1;
    for (std::size_t at = home(cell) & mask;; at = (at + 1) & mask) {
      Slot& s = slots_[at];
      if (s.generation != generation_) break;
      if (s.cell == cell) return false;
    }
    if (2 * (size_ + 1) > slots_.size()) grow();
    place(cell);
    return true;
  }

 private:
  struct Slot {
    const void* cell = nullptr;
    std::uint32_t generation = 0;  // the slot holds a member when it equals generation_
  };
  static constexpr std::size_t kLeast = 64;

  static std::size_t home(const void* cell) {
    return static_cast<std::size_t>((reinterpret_cast<std::uintptr_t>(cell) >> 4) * 0x9E3779B97F4A7C15ull >> 32);
  }
  void place(const void* cell) {
    const std::size_t mask = slots_.size() - 1;
    std::size_t at = home(cell) & mask;
    while (slots_[at].generation == generation_) at = (at + 1) & mask;
    slots_[at] = {cell, generation_};
    ++size_;
  }
  void grow() {
    std::vector<Slot> old(2 * slots_.size());
    old.swap(slots_);
    const std::uint32_t members = generation_;
    size_ = 0;
    generation_ = 1;
    for (const Slot& s : old)
      if (s.generation == members) place(s.cell);
  }

  std::vector<Slot> slots_;
  std::uint32_t generation_ = 1;
  std::size_t size_ = 0;
};

}  // namespace convect::core
