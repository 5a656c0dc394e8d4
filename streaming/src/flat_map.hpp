#pragma once
// A map from 64-bit keys (vertex ids, core::edge_key) to values in one flat open-addressing
// table with linear probing, filled to at most three quarters: the held sheets' maps of the
// active band (held_sheets.hpp), where a node-based map spent an allocation and a free on each of
// the millions of facets an open scan's stream holds and writes, and about 50 bytes an entry
// (a count per edge: 16 to 32 bytes here, the key kept as two 32-bit halves). Inserting or
// erasing moves the entries: pointers into the map hold only until the next insertion or erasure.
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <utility>
#include <vector>

namespace convect::streaming {

template <class Value>
class FlatMap {
 public:
  /// Never a key: marks an empty slot (no id or edge key reaches it).
  static constexpr std::uint64_t kEmpty = ~std::uint64_t{0};

  FlatMap() { reset(kLeast); }

  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  /// The slots the table holds (a power of two).
  std::size_t capacity() const { return slots_.size(); }

  /// The value of `key`, or null.
  Value* find(std::uint64_t key) {
    const std::size_t at = slot_of(key);
    return at == kNone ? nullptr : &slots_[at].value;
  }
  bool contains(std::uint64_t key) const { return slot_of(key) != kNone; }
  /// The value of `key`, which must be there (std::out_of_range otherwise).
  Value& at(std::uint64_t key) {
    Value* v = find(key);
    if (!v) throw std::out_of_range("FlatMap::at: no such key");
    return *v;
  }

  /// The value of `key`, made from `value` when the key was not there; and whether it was made.
  std::pair<Value*, bool> try_emplace(std::uint64_t key, Value value = Value()) {
    if (Value* v = find(key)) return {v, false};
    if (4 * (size_ + 1) > 3 * slots_.size()) rehash(2 * slots_.size());
    return {place(key, std::move(value)), true};
  }
  Value& operator[](std::uint64_t key) { return *try_emplace(key).first; }

  /// Removes `key`; false when it was not there.
  bool erase(std::uint64_t key) {
    std::size_t hole = slot_of(key);
    if (hole == kNone) return false;
    // Backward-shift deletion: each later entry of the run whose home does not lie in the cyclic
    // range (hole, slot] moves into the hole, so that no lookup meets an empty slot before its key.
    const std::size_t mask = slots_.size() - 1;
    for (std::size_t next = (hole + 1) & mask; !slots_[next].empty(); next = (next + 1) & mask) {
      const std::size_t h = home(slots_[next].key());
      const bool stays = hole <= next ? (hole < h && h <= next) : (hole < h || h <= next);
      if (stays) continue;
      slots_[hole] = std::move(slots_[next]);
      hole = next;
    }
    slots_[hole] = Slot{};
    --size_;
    return true;
  }

  /// Calls visit(key, value) for every entry, in no particular order.
  template <class Visit>
  void for_each(const Visit& visit) const {
    for (const Slot& s : slots_)
      if (!s.empty()) visit(s.key(), s.value);
  }

  /// Removes the entries for which gone(key, value). The table keeps its slots (they fill again
  /// as a band's entries come back), unless the rest would fill less than an eighth of them.
  template <class Gone>
  void erase_if(const Gone& gone) {
    size_ = 0;
    for (Slot& s : slots_) {
      if (s.empty()) continue;
      if (gone(s.key(), s.value)) {
        s = Slot{};
      } else {
        ++size_;
      }
    }
    if (slots_.size() > kLeast && 8 * size_ < slots_.size()) {
      std::size_t capacity = kLeast;
      while (capacity < 2 * size_) capacity *= 2;
      rehash(capacity);
      return;
    }
    // The emptied slots broke probe runs: each entry is placed again, in slot order from an empty
    // slot on, so that it moves only back toward its home, into a run already whole.
    const std::size_t mask = slots_.size() - 1;
    std::size_t first_empty = 0;
    while (!slots_[first_empty].empty()) ++first_empty;  // at most three quarters are full
    for (std::size_t n = 1; n <= slots_.size(); ++n) {
      const std::size_t at = (first_empty + n) & mask;
      if (slots_[at].empty()) continue;
      Slot s = std::move(slots_[at]);
      slots_[at] = Slot{};
      --size_;
      place(s.key(), std::move(s.value));
    }
  }

 private:
  struct Slot {
    std::uint32_t low = ~std::uint32_t{0}, high = ~std::uint32_t{0};
    Value value{};
    std::uint64_t key() const { return (std::uint64_t{high} << 32) | low; }
    bool empty() const { return key() == kEmpty; }
  };
  static constexpr std::size_t kLeast = 64;
  static constexpr std::size_t kNone = ~std::size_t{0};

  std::size_t home(std::uint64_t key) const {
    return static_cast<std::size_t>((key * 0x9E3779B97F4A7C15ull) >> 32) & (slots_.size() - 1);
  }
  std::size_t slot_of(std::uint64_t key) const {
    const std::size_t mask = slots_.size() - 1;
    for (std::size_t at = home(key);; at = (at + 1) & mask) {
      if (slots_[at].key() == key) return at;
      if (slots_[at].empty()) return kNone;
    }
  }
  void reset(std::size_t capacity) {
    slots_.clear();
    slots_.resize(capacity);
    size_ = 0;
  }
  Value* place(std::uint64_t key, Value value) {
    const std::size_t mask = slots_.size() - 1;
    std::size_t at = home(key);
    while (!slots_[at].empty()) at = (at + 1) & mask;
    slots_[at].low = static_cast<std::uint32_t>(key);
    slots_[at].high = static_cast<std::uint32_t>(key >> 32);
    slots_[at].value = std::move(value);
    ++size_;
    return &slots_[at].value;
  }
  /// The entries in a table of `capacity` slots.
  void rehash(std::size_t capacity) {
    std::vector<Slot> old;
    old.swap(slots_);
    reset(capacity);
    for (Slot& s : old)
      if (!s.empty()) place(s.key(), std::move(s.value));
  }

  std::vector<Slot> slots_;
  std::size_t size_ = 0;
};

}  // namespace convect::streaming
