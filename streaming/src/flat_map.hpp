#pragma once
// A map from 64-bit keys (vertex ids, core::edge_key) to values in one flat open-addressing
// table with linear probing: the held sheets' maps of the active band (held_sheets.hpp), where a
// node-based map spent an allocation and a free on each of the millions of facets an open scan's
// stream holds and writes. Inserting or erasing moves the entries: pointers into the map hold
// only until the next insertion or erasure.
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
    if (2 * (size_ + 1) > slots_.size()) grow();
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
    for (std::size_t next = (hole + 1) & mask; slots_[next].key != kEmpty; next = (next + 1) & mask) {
      const std::size_t h = home(slots_[next].key);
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
      if (s.key != kEmpty) visit(s.key, s.value);
  }

 private:
  struct Slot {
    std::uint64_t key = kEmpty;
    Value value{};
  };
  static constexpr std::size_t kLeast = 64;
  static constexpr std::size_t kNone = ~std::size_t{0};

  std::size_t home(std::uint64_t key) const {
    return static_cast<std::size_t>((key * 0x9E3779B97F4A7C15ull) >> 32) & (slots_.size() - 1);
  }
  std::size_t slot_of(std::uint64_t key) const {
    const std::size_t mask = slots_.size() - 1;
    for (std::size_t at = home(key);; at = (at + 1) & mask) {
      if (slots_[at].key == key) return at;
      if (slots_[at].key == kEmpty) return kNone;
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
    while (slots_[at].key != kEmpty) at = (at + 1) & mask;
    slots_[at].key = key;
    slots_[at].value = std::move(value);
    ++size_;
    return &slots_[at].value;
  }
  void grow() {
    std::vector<Slot> old;
    old.swap(slots_);
    reset(2 * old.size());
    for (Slot& s : old)
      if (s.key != kEmpty) place(s.key, std::move(s.value));
  }

  std::vector<Slot> slots_;
  std::size_t size_ = 0;
};

}  // namespace convect::streaming
