#pragma once
// The cells waiting to become final (paper 001 section 3.2), by the sweep coordinate the bound
// must pass before they can be (FutureRegion::final_threshold). The bound only rises, so a bucket
// queue over the box's extent along the axis does: each slice takes the buckets the bound passed
// whole and looks into the one it stands in. (A binary heap spent about a tenth of a 1M stream on
// an order nothing needs.)
//
// Most cells of the active band wait here, so an entry is kept small: a bucket is a chain of
// fixed blocks from one store (vectors' doubling left about 40% of the queue's bytes unused;
// spare blocks are freed as the queue shrinks), and an entry holds the cell and, as a float,
// where its threshold lies inside its bucket: 12 bytes instead of 16 (a double and a handle).
// The 16M triceratops scan's queue held 46 MB of its peak as vectors of 16-byte entries
// (fifty-second session).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <memory>
#include <utility>
#include <vector>

#include "convect/core/delaunay.hpp"
#include "convect/core/release.hpp"

namespace convect::streaming {

class FinalityQueue {
 public:
  /// Entries a block holds. A small stream's cells spread over many buckets, each with a block at
  /// least: 4,097 blocks of 392 bytes at most (with blocks of 2 KB, a 1,500-point stream needed
  /// more than the server's 4 MB session limit in a test).
  static constexpr std::uint32_t kBlockEntries = 32;
  static constexpr std::size_t kBlockBytes = 8 + 12 * kBlockEntries;

  /// [lo, hi]: the box's extent along the sweep axis.
  FinalityQueue(double lo, double hi)
      : lo_(lo), width_((hi > lo ? hi - lo : 1.0) / kBuckets), buckets_(kBuckets + 1) {}

  /// Cell c waits until the bound exceeds `threshold` (-infinity: at once; +infinity or NaN: the
  /// end).
  void push(double threshold, core::Cell_handle c) {
    const std::size_t b = bucket(threshold);
    append(buckets_[b], quantum(threshold, b), c);
    if (b < next_) next_ = b;
    ++size_;
  }

  /// Takes out every cell pushed with a threshold below `bound` (every cell with `all`) and calls
  /// visit(c) on it; a cell for which visit returns true waits again, until the bound exceeds
  /// `bound`. A cell whose threshold is above the bound by less than a float's precision of the
  /// bound's place in its bucket may come out too, early (never late): its visit finds it not
  /// final yet and sends it back.
  template <class Visit>
  void take_below(double bound, bool all, const Visit& visit) {
    const std::size_t stop = all ? buckets_.size() : bucket(bound);
    for (std::size_t b = next_; b < stop; ++b) {
      const Chain chain = std::exchange(buckets_[b], Chain{});  // the bound has passed
      size_ -= chain.size;
      for (std::uint32_t k = chain.head; k != kNone;) {
        const Block& block = *store_[k];
        for (std::uint32_t i = 0; i < block.count; ++i)
          if (visit(block.cell[i])) retry_.push_back(block.cell[i]);
        const std::uint32_t next = block.next;
        spare_.push_back(k);
        k = next;
      }
    }
    if (!all && stop < buckets_.size()) {  // the bucket the bound stands in: thresholds either side
      const std::uint32_t limit = std::min(quantum(bound, stop), kNever - 1);
      size_ -= keep_if(buckets_[stop], [&](std::uint32_t q, core::Cell_handle c) {
        if (q > limit) return true;
        if (visit(c)) retry_.push_back(c);
        return false;
      });
    }
    next_ = std::min(stop, buckets_.size() - 1);
    for (core::Cell_handle c : retry_) push(bound, c);
    retry_.clear();
    trim();
  }

  /// Drops the entries of the cells for which gone(c).
  template <class Gone>
  void erase_if(const Gone& gone) {
    for (Chain& chain : buckets_) size_ -= keep_if(chain, [&](std::uint32_t, core::Cell_handle c) { return !gone(c); });
    trim();
  }

  /// Empties it and gives its entries' memory back (an eviction's rebuild refills it only once
  /// its own tables are gone).
  void clear() {
    for (Chain& chain : buckets_) chain = Chain{};
    core::release(store_);
    core::release(spare_);
    core::release(vacant_);
    core::release(retry_);
    size_ = 0;
    next_ = 0;
  }
  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  /// The memory its entries hold, in bytes.
  std::size_t capacity_bytes() const {
    return buckets_.capacity() * sizeof(Chain) + blocks() * sizeof(Block) +
           store_.capacity() * sizeof(std::unique_ptr<Block>) +
           (spare_.capacity() + vacant_.capacity()) * sizeof(std::uint32_t) + retry_.capacity() * sizeof(core::Cell_handle);
  }

 private:
  static constexpr std::size_t kBuckets = 1u << 12;
  static constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();
  static constexpr std::uint32_t kNever = std::numeric_limits<std::uint32_t>::max();  // beyond every finite quantum

  struct Block {
    std::uint32_t next = kNone;  // the chain's next block in the store
    std::uint32_t count = 0;
    std::array<std::uint32_t, kBlockEntries> quantum;
    std::array<core::Cell_handle, kBlockEntries> cell;
  };
  static_assert(sizeof(Block) == kBlockBytes);
  /// A bucket's blocks, in push order; all are full but the last.
  struct Chain {
    std::uint32_t head = kNone, tail = kNone;
    std::size_t size = 0;
  };

  /// Bucket b < kBuckets holds the thresholds in [lo + b width, lo + (b + 1) width) (the first
  /// also those below lo); the last, those at the box's top and beyond.
  std::size_t bucket(double threshold) const {
    const double b = std::floor((threshold - lo_) / width_);
    if (!(b < double(kBuckets))) return kBuckets;  // +infinity and NaN included
    return b < 0 ? 0 : static_cast<std::size_t>(b);
  }
  /// Where `threshold` lies in bucket b: its distance from the bucket's floor, rounded down to a
  /// float and mapped to an integer in the same order. It never decreases as the threshold grows,
  /// so a threshold below the bound never gets a quantum above the bound's; they are equal only
  /// within a float's precision (2^-24) of that distance. +infinity and NaN: kNever.
  std::uint32_t quantum(double threshold, std::size_t b) const {
    if (!(threshold < std::numeric_limits<double>::infinity())) return kNever;
    const double from_floor = threshold - (lo_ + double(b) * width_);
    float f = static_cast<float>(from_floor);
    if (double(f) > from_floor) f = std::nextafter(f, -std::numeric_limits<float>::infinity());
    std::uint32_t bits;
    std::memcpy(&bits, &f, sizeof bits);
    return bits & 0x80000000u ? ~bits : bits | 0x80000000u;  // negative floats reversed, below the rest
  }

  /// The blocks allocated: in a chain or spare.
  std::size_t blocks() const { return store_.size() - vacant_.size(); }
  std::uint32_t new_block() {
    if (!spare_.empty()) {
      const std::uint32_t k = spare_.back();
      spare_.pop_back();
      store_[k]->next = kNone;
      store_[k]->count = 0;
      return k;
    }
    if (vacant_.empty()) {
      vacant_.push_back(static_cast<std::uint32_t>(store_.size()));
      store_.emplace_back();
    }
    const std::uint32_t k = vacant_.back();
    vacant_.pop_back();
    store_[k] = std::make_unique<Block>();
    return k;
  }
  /// Frees the spare blocks beyond an eighth of those in use (and a few): the queue shrinks as a
  /// rebuild's refill finalizes, and its spare blocks would otherwise stay until the next one.
  void trim() {
    const std::size_t keep = (blocks() - spare_.size()) / 8 + 16;
    while (spare_.size() > keep) {
      store_[spare_.back()].reset();
      vacant_.push_back(spare_.back());
      spare_.pop_back();
    }
  }
  void append(Chain& chain, std::uint32_t quantum, core::Cell_handle c) {
    if (chain.tail == kNone || store_[chain.tail]->count == kBlockEntries) {
      const std::uint32_t k = new_block();
      (chain.tail == kNone ? chain.head : store_[chain.tail]->next) = k;
      chain.tail = k;
    }
    Block& block = *store_[chain.tail];
    block.quantum[block.count] = quantum;
    block.cell[block.count] = c;
    ++block.count;
    ++chain.size;
  }
  /// Keeps, in order, the entries for which keep(quantum, cell); returns how many went. The
  /// blocks emptied become spare.
  template <class Keep>
  std::size_t keep_if(Chain& chain, const Keep& keep) {
    std::uint32_t to = chain.head, at = 0;  // where the next kept entry goes
    std::size_t kept = 0;
    for (std::uint32_t k = chain.head; k != kNone; k = store_[k]->next) {
      const Block& from = *store_[k];
      for (std::uint32_t i = 0; i < from.count; ++i) {
        if (!keep(from.quantum[i], from.cell[i])) continue;
        if (at == kBlockEntries) to = store_[to]->next, at = 0;
        Block& into = *store_[to];
        into.quantum[at] = from.quantum[i];
        into.cell[at] = from.cell[i];
        ++at, ++kept;
      }
    }
    const std::size_t gone = chain.size - kept;
    if (gone == 0) return 0;
    std::uint32_t k = kept == 0 ? chain.head : std::exchange(store_[to]->next, kNone);
    for (; k != kNone; k = store_[k]->next) spare_.push_back(k);
    if (kept == 0) {
      chain = Chain{};
    } else {
      store_[to]->count = at;
      chain.tail = to;
      chain.size = kept;
    }
    return gone;
  }

  double lo_, width_;
  std::vector<Chain> buckets_;
  std::vector<std::unique_ptr<Block>> store_;  // null where a block was freed
  std::vector<std::uint32_t> spare_;            // blocks in no chain, for the next pushes
  std::vector<std::uint32_t> vacant_;           // places of the store without a block
  std::vector<core::Cell_handle> retry_;
  std::size_t next_ = 0;  // the buckets below it are empty
  std::size_t size_ = 0;
};

}  // namespace convect::streaming
