// FlatMap against std::unordered_map under a random mix of insertions, lookups and erasures on
// keys that collide in a small table (its probe runs, and the backward shift that keeps them
// whole when an entry leaves), then every entry read back; and erase_if against the same
// erasures on a standard map.
#include <gtest/gtest.h>

#include <random>
#include <unordered_map>
#include <vector>

#include "flat_map.hpp"

namespace convect::streaming {
namespace {

TEST(FlatMap, AgreesWithAStandardMapUnderInsertionsAndErasures) {
  std::mt19937_64 rng(5);
  FlatMap<std::uint32_t> map;
  std::unordered_map<std::uint64_t, std::uint32_t> reference;
  // Few distinct keys, so that erased keys come back and runs form and break.
  auto key = [&] { return (rng() % 3000) * 0x100000001ull; };
  for (int step = 0; step < 200000; ++step) {
    const std::uint64_t k = key();
    switch (rng() % 4) {
      case 0:
      case 1: {
        const auto value = static_cast<std::uint32_t>(rng());
        const bool made = map.try_emplace(k, value).second;
        ASSERT_EQ(made, reference.try_emplace(k, value).second) << "step " << step;
        ++map[k];
        ++reference[k];
        break;
      }
      case 2:
        ASSERT_EQ(map.erase(k), reference.erase(k) == 1) << "step " << step;
        break;
      default: {
        const std::uint32_t* got = map.find(k);
        const auto want = reference.find(k);
        ASSERT_EQ(got != nullptr, want != reference.end()) << "step " << step;
        if (got) {
          ASSERT_EQ(*got, want->second) << "step " << step;
        }
      }
    }
    ASSERT_EQ(map.size(), reference.size());
  }
  std::size_t visited = 0;
  map.for_each([&](std::uint64_t k, std::uint32_t v) {
    ++visited;
    ASSERT_EQ(reference.at(k), v);
  });
  EXPECT_EQ(visited, reference.size());
  for (const auto& [k, v] : reference) EXPECT_EQ(map.at(k), v);
  EXPECT_THROW(map.at(7), std::out_of_range);
}

TEST(FlatMap, EraseIfKeepsTheRestFindableAndShrinksTheTable) {
  std::mt19937_64 rng(11);
  FlatMap<std::uint32_t> map;
  std::unordered_map<std::uint64_t, std::uint32_t> reference;
  for (int n = 0; n < 100000; ++n) {
    const std::uint64_t k = rng() >> 1;  // never the empty key
    map[k] = static_cast<std::uint32_t>(n);
    reference[k] = static_cast<std::uint32_t>(n);
  }
  const std::size_t full = map.capacity();
  EXPECT_LE(4 * map.size(), 3 * full);
  // Half go, by value, and some more by key.
  auto gone = [](std::uint64_t k, std::uint32_t v) { return v % 2 != 0 || k % 7 == 0; };
  map.erase_if(gone);
  for (auto e = reference.begin(); e != reference.end();) e = gone(e->first, e->second) ? reference.erase(e) : ++e;
  ASSERT_EQ(map.size(), reference.size());
  for (const auto& [k, v] : reference) ASSERT_EQ(map.at(k), v);
  std::size_t visited = 0;
  map.for_each([&](std::uint64_t k, std::uint32_t v) {
    ++visited;
    EXPECT_FALSE(gone(k, v));
  });
  EXPECT_EQ(visited, reference.size());
  EXPECT_EQ(map.capacity(), full);  // the slots stay for the band's next entries
  // Most of the rest go: the table shrinks to them.
  auto most = [](std::uint64_t k, std::uint32_t) { return k % 50 != 0; };
  map.erase_if(most);
  for (auto e = reference.begin(); e != reference.end();) e = most(e->first, e->second) ? reference.erase(e) : ++e;
  ASSERT_EQ(map.size(), reference.size());
  for (const auto& [k, v] : reference) ASSERT_EQ(map.at(k), v);
  EXPECT_LT(map.capacity(), full / 8);
  EXPECT_GE(map.capacity(), 2 * map.size());
  // The shrunk table takes new keys and erasures as before.
  for (int n = 0; n < 1000; ++n) {
    const std::uint64_t k = rng() >> 1;
    EXPECT_TRUE(map.try_emplace(k, 1).second);
    EXPECT_TRUE(map.erase(k));
  }
  EXPECT_EQ(map.size(), reference.size());
}

}  // namespace
}  // namespace convect::streaming
