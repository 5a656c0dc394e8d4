#include "convect/core/key_sort.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <random>

namespace convect {
namespace {

/// sort_keys against std::stable_sort of the positions by key.
void expect_sorted_like_stable_sort(const std::vector<std::uint64_t>& input) {
  std::vector<std::uint32_t> expected(input.size());
  std::iota(expected.begin(), expected.end(), 0u);
  std::stable_sort(expected.begin(), expected.end(), [&](std::uint32_t a, std::uint32_t b) { return input[a] < input[b]; });
  std::vector<std::uint64_t> keys(input);
  const std::vector<std::uint32_t> order = core::sort_keys(keys);
  ASSERT_EQ(order, expected);
  for (std::size_t p = 0; p < keys.size(); ++p) EXPECT_EQ(keys[p], input[order[p]]);
}

TEST(KeySort, SortsStablyWithThePermutation) {
  std::mt19937_64 random(7);
  // Edge-like keys (two ids below 2^20, many repeated), keys over all 64 bits, a few distinct.
  std::vector<std::uint64_t> edges, wide, few;
  for (int i = 0; i < 50000; ++i) {
    const std::uint64_t a = random() % (1u << 20), b = random() % (1u << 20);
    edges.push_back(a << 32 | b);
    if (i % 3 == 0) edges.push_back(a << 32 | b);
    wide.push_back(random());
    few.push_back(random() % 5 << 60 | 3);
  }
  expect_sorted_like_stable_sort(edges);
  expect_sorted_like_stable_sort(wide);
  expect_sorted_like_stable_sort(few);
}

TEST(KeySort, EmptyAndEqualKeys) {
  expect_sorted_like_stable_sort({});
  expect_sorted_like_stable_sort({42});
  expect_sorted_like_stable_sort(std::vector<std::uint64_t>(1000, 0x8000000000000001ull));
  expect_sorted_like_stable_sort({~0ull, 0, ~0ull, 1, 0});
}

}  // namespace
}  // namespace convect
