#pragma once
// The cells waiting to become final (paper 001 section 3.2), by the sweep coordinate the bound
// must pass before they can be (FutureRegion::final_threshold). The bound only rises, so a bucket
// queue over the box's extent along the axis does: each slice takes the buckets the bound passed
// whole and looks into the one it stands in. (A binary heap spent about a tenth of a 1M stream on
// an order nothing needs.)
#include <cmath>
#include <cstddef>
#include <vector>

#include "convect/core/delaunay.hpp"
#include "convect/core/release.hpp"

namespace convect::streaming {

class FinalityQueue {
 public:
  /// [lo, hi]: the box's extent along the sweep axis.
  FinalityQueue(double lo, double hi)
      : lo_(lo), width_((hi > lo ? hi - lo : 1.0) / kBuckets), buckets_(kBuckets + 1) {}

  /// Cell c waits until the bound exceeds `threshold` (-infinity: at once; +infinity: the end).
  void push(double threshold, core::Cell_handle c) {
    const std::size_t b = bucket(threshold);
    buckets_[b].push_back({threshold, c});
    if (b < next_) next_ = b;
    ++size_;
  }

  /// Takes out every cell pushed with a threshold below `bound` (every cell with `all`) and calls
  /// visit(c) on it; a cell for which visit returns true waits again, until the bound exceeds
  /// `bound`.
  template <class Visit>
  void take_below(double bound, bool all, const Visit& visit) {
    const std::size_t stop = all ? buckets_.size() : bucket(bound);
    for (std::size_t b = next_; b < stop; ++b) {
      std::vector<Entry> entries;
      entries.swap(buckets_[b]);  // the bound has passed: its memory goes back after the visits
      size_ -= entries.size();
      for (const Entry& e : entries)
        if (visit(e.cell)) retry_.push_back(e.cell);
    }
    if (!all && stop < buckets_.size()) {  // the bucket the bound stands in: thresholds either side
      std::vector<Entry>& here = buckets_[stop];
      std::size_t kept = 0;
      for (std::size_t k = 0; k < here.size(); ++k) {
        const Entry e = here[k];
        if (e.threshold >= bound) {
          here[kept++] = e;
        } else if (visit(e.cell)) {
          retry_.push_back(e.cell);
        }
      }
      size_ -= here.size() - kept;
      here.resize(kept);
    }
    next_ = std::min(stop, buckets_.size() - 1);
    for (core::Cell_handle c : retry_) push(bound, c);
    retry_.clear();
  }

  /// Drops the entries of the cells for which gone(c).
  template <class Gone>
  void erase_if(const Gone& gone) {
    size_ = 0;
    for (std::vector<Entry>& entries : buckets_) {
      std::size_t kept = 0;
      for (const Entry& e : entries)
        if (!gone(e.cell)) entries[kept++] = e;
      entries.resize(kept);
      size_ += kept;
    }
  }

  /// Empties it and gives its entries' memory back (an eviction's rebuild refills it only once
  /// its own tables are gone).
  void clear() {
    for (std::vector<Entry>& entries : buckets_) core::release(entries);
    core::release(retry_);
    size_ = 0;
    next_ = 0;
  }
  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  /// The memory its entries hold, in bytes.
  std::size_t capacity_bytes() const {
    std::size_t bytes = buckets_.capacity() * sizeof(std::vector<Entry>);
    for (const std::vector<Entry>& entries : buckets_) bytes += entries.capacity() * sizeof(Entry);
    return bytes;
  }

 private:
  static constexpr std::size_t kBuckets = 1u << 12;
  struct Entry {
    double threshold;
    core::Cell_handle cell;
  };
  /// Bucket b < kBuckets holds the thresholds in [lo + b width, lo + (b + 1) width) (the first
  /// also those below lo); the last, those at the box's top and beyond.
  std::size_t bucket(double threshold) const {
    const double b = std::floor((threshold - lo_) / width_);
    if (!(b < double(kBuckets))) return kBuckets;  // +infinity and NaN included
    return b < 0 ? 0 : static_cast<std::size_t>(b);
  }

  double lo_, width_;
  std::vector<std::vector<Entry>> buckets_;
  std::vector<core::Cell_handle> retry_;
  std::size_t next_ = 0;  // the buckets below it are empty
  std::size_t size_ = 0;
};

}  // namespace convect::streaming
