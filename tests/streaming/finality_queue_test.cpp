// FinalityQueue against its definition: a take at bound b hands out exactly the cells pushed
// with a threshold below b and not handed out yet (a brute-force list says which), whatever
// the thresholds (below the box, inside it, at its top, beyond it, infinite); a cell sent back
// waits until the bound exceeds the one it was sent back at; the last take hands out the rest.
#include <gtest/gtest.h>

#include <cmath>
#include <iterator>
#include <limits>
#include <map>
#include <random>
#include <set>

#include "../core/engine/test_points.hpp"
#include "finality_queue.hpp"

namespace convect::test {
namespace {

TEST(FinalityQueue, HandsOutTheCellsWhoseThresholdTheBoundPassed) {
  core::Delaunay dt;
  for (const Vec3& p : random_in_cube(200, 4)) dt.insert(core::Point(p.x, p.y, p.z));
  std::vector<core::Cell_handle> cells;
  for (auto c = dt.all_cells_begin(); c != dt.all_cells_end(); ++c) cells.push_back(c);
  ASSERT_GT(cells.size(), 500u);

  const double inf = std::numeric_limits<double>::infinity();
  streaming::FinalityQueue queue(-1, 1);
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> spread(-1.5, 1.5);
  std::map<core::Cell_handle, double> waiting;  // the brute force: cell -> threshold
  auto push = [&](core::Cell_handle c, double threshold) {
    queue.push(threshold, c);
    waiting[c] = threshold;
  };
  std::size_t next = 0;
  double bound = -1.2;
  std::size_t taken_total = 0, sent_back = 0;
  for (int step = 0; step < 40; ++step) {
    for (int k = 0; k < 20 && next < cells.size(); ++k, ++next) {  // thresholds of every kind
      const double t = next % 17 == 0 ? -inf : next % 19 == 0 ? inf : next % 23 == 0 ? 1.0 : spread(rng);
      push(cells[next], t);
    }
    bound += 0.06;
    std::set<core::Cell_handle> expected, got;
    for (const auto& [c, t] : waiting)
      if (t < bound) expected.insert(c);
    std::vector<core::Cell_handle> back;
    queue.take_below(bound, false, [&](core::Cell_handle c) {
      EXPECT_TRUE(got.insert(c).second);  // once each
      const bool again = (got.size() % 5) == 0;
      if (again) back.push_back(c);
      return again;
    });
    // Every cell due comes out; one not due only if its threshold is within a float's precision
    // of the bound (relative to the bound's bucket floor, or the box's top beyond it).
    for (core::Cell_handle c : expected) EXPECT_TRUE(got.count(c));
    for (core::Cell_handle c : got) {
      if (!expected.count(c)) {
        EXPECT_LT(waiting.at(c) - bound, 1e-7);
      }
    }
    for (core::Cell_handle c : got) waiting.erase(c);
    for (core::Cell_handle c : back) waiting[c] = bound;  // waits for a bound beyond this one
    taken_total += got.size() - back.size();
    sent_back += back.size();
    EXPECT_EQ(queue.size(), waiting.size());
  }
  EXPECT_GT(sent_back, 0u);
  EXPECT_GT(taken_total, 100u);
  ASSERT_FALSE(waiting.empty());  // the infinite thresholds at least
  std::set<core::Cell_handle> rest;
  queue.take_below(bound, true, [&](core::Cell_handle c) {
    rest.insert(c);
    return false;
  });
  std::set<core::Cell_handle> expected_rest;
  for (const auto& [c, t] : waiting) expected_rest.insert(c);
  EXPECT_EQ(rest, expected_rest);
  EXPECT_TRUE(queue.empty());
}

TEST(FinalityQueue, ErasesWhatIsGone) {
  core::Delaunay dt;
  for (const Vec3& p : random_in_cube(50, 5)) dt.insert(core::Point(p.x, p.y, p.z));
  streaming::FinalityQueue queue(0, 1);
  std::set<core::Cell_handle> kept;
  std::size_t n = 0;
  for (auto c = dt.all_cells_begin(); c != dt.all_cells_end(); ++c, ++n) {
    queue.push(0.01 * double(n % 100), c);
    if (n % 3 != 0) kept.insert(c);
  }
  queue.erase_if([&](core::Cell_handle c) { return !kept.count(c); });
  EXPECT_EQ(queue.size(), kept.size());
  std::set<core::Cell_handle> rest;
  queue.take_below(2.0, false, [&](core::Cell_handle c) {
    rest.insert(c);
    return false;
  });
  EXPECT_EQ(rest, kept);
}

TEST(FinalityQueue, ComesOutEarlyOnlyWithinAQuantumOfTheBound) {
  core::Delaunay dt;
  for (const Vec3& p : random_in_cube(20, 7)) dt.insert(core::Point(p.x, p.y, p.z));
  const core::Cell_handle near = dt.all_cells_begin(), far = std::next(near);
  // Buckets of 2^-12; 0.3 is 1.95e-4 above its bucket's floor, where floats step by 2^-36.
  streaming::FinalityQueue queue(0, 1);
  const double bound = 0.3;
  queue.push(std::nextafter(bound, 1.0), near);  // the bound's own float: may come out
  queue.push(bound + std::ldexp(1.0, -30), far);  // 64 float steps beyond: must not
  std::set<core::Cell_handle> got;
  queue.take_below(bound, false, [&](core::Cell_handle c) {
    got.insert(c);
    return true;  // not final yet: it waits again
  });
  EXPECT_FALSE(got.count(far));
  EXPECT_EQ(queue.size(), 2u);
  got.clear();
  queue.take_below(bound + std::ldexp(1.0, -28), false, [&](core::Cell_handle c) { return got.insert(c), false; });
  EXPECT_EQ(got, (std::set<core::Cell_handle>{near, far}));
  EXPECT_TRUE(queue.empty());
}

TEST(FinalityQueue, EntriesTakeTwelveBytesAndEmptiedBlocksAreFreed) {
  core::Delaunay dt;
  for (const Vec3& p : random_in_cube(200, 8)) dt.insert(core::Point(p.x, p.y, p.z));
  std::vector<core::Cell_handle> cells;
  for (auto c = dt.all_cells_begin(); c != dt.all_cells_end(); ++c) cells.push_back(c);
  streaming::FinalityQueue queue(0, 1);
  const std::size_t empty_bytes = queue.capacity_bytes();
  constexpr std::size_t kEntries = 60000, kUsedBuckets = 10;
  auto fill = [&](double from) {
    for (std::size_t n = 0; n < kEntries; ++n)
      queue.push(from + double(n % kUsedBuckets) / 4096 + 1e-5, cells[n % cells.size()]);
  };
  fill(0.25);
  const std::size_t bytes = queue.capacity_bytes() - empty_bytes;
  // 12 bytes an entry, at most a partly filled block a bucket, a block's header and the store's
  // index (two pointers a block, with the vector's slack).
  constexpr std::size_t kBlock = streaming::FinalityQueue::kBlockBytes, kBlocks = kEntries / streaming::FinalityQueue::kBlockEntries;
  EXPECT_LE(bytes, kEntries * 12 + kUsedBuckets * kBlock + kBlocks * 24 + 1024);
  EXPECT_GE(bytes, kEntries * 12);
  std::size_t taken = 0;
  queue.take_below(0.5, false, [&](core::Cell_handle) { return ++taken, false; });
  EXPECT_EQ(taken, kEntries);
  // Emptied, it keeps a few spare blocks and the indexes of the store.
  EXPECT_LE(queue.capacity_bytes() - empty_bytes, 16 * kBlock + kBlocks * 24);
  fill(0.6);
  EXPECT_LE(queue.capacity_bytes() - empty_bytes, bytes + kBlocks * 16);  // the index lists grew
  EXPECT_EQ(queue.size(), kEntries);
}

TEST(FinalityQueue, ClearGivesItsEntriesMemoryBack) {
  // The eviction rebuild clears the queue before its archive takes its room: an emptied queue
  // that kept its entries' capacity held 46 MB of the 16M scan's peak.
  core::Delaunay dt;
  for (const Vec3& p : random_in_cube(200, 6)) dt.insert(core::Point(p.x, p.y, p.z));
  streaming::FinalityQueue queue(0, 1);
  const std::size_t empty_bytes = queue.capacity_bytes();
  for (int round = 0; round < 20; ++round)
    for (auto c = dt.all_cells_begin(); c != dt.all_cells_end(); ++c) queue.push(0.5, c);
  ASSERT_GT(queue.capacity_bytes(), empty_bytes + 10000);
  queue.clear();
  EXPECT_TRUE(queue.empty());
  EXPECT_EQ(queue.capacity_bytes(), empty_bytes);
  // It takes cells again as before.
  queue.push(0.25, dt.all_cells_begin());
  std::size_t taken = 0;
  queue.take_below(0.3, false, [&](core::Cell_handle) { return ++taken, false; });
  EXPECT_EQ(taken, 1u);
}

}  // namespace
}  // namespace convect::test
