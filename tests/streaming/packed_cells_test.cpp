// PackedCells against a plain array of the same fields: every field reads back what was last
// written to it, whatever the widths (fields straddling two words, 32-bit fields), and writing
// one field leaves its neighbours alone.
#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "packed_cells.hpp"

namespace convect::test {
namespace {

using streaming::PackedCells;

struct Plain {
  std::array<std::uint32_t, 4> vertex{}, neighbour{};
  std::uint16_t bits = 0;
};

void round_trip(std::size_t count, std::uint32_t vertices, unsigned seed) {
  PackedCells packed(count, vertices);
  std::vector<Plain> plain(count);
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<std::uint32_t> vertex(0, vertices - 1);
  std::uniform_int_distribution<std::uint32_t> cell(0, static_cast<std::uint32_t>(count - 1));
  std::uniform_int_distribution<int> bits(0, 0xffff), field(0, 8), index(0, 3);
  for (std::size_t round = 0; round < 6 * count; ++round) {  // random writes, in any order, some twice
    const std::size_t c = cell(rng);
    const int f = field(rng), i = index(rng);
    if (f < 4) {
      plain[c].vertex[i] = vertex(rng);
      packed.set_vertex(c, i, plain[c].vertex[i]);
    } else if (f < 8) {
      plain[c].neighbour[i] = cell(rng);
      packed.set_neighbour(c, i, plain[c].neighbour[i]);
    } else {
      plain[c].bits = static_cast<std::uint16_t>(bits(rng));
      packed.set_bits(c, plain[c].bits);
    }
  }
  ASSERT_EQ(packed.size(), count);
  for (std::size_t c = 0; c < count; ++c) {
    for (int i = 0; i < 4; ++i) {
      ASSERT_EQ(packed.vertex(c, i), plain[c].vertex[i]) << "cell " << c << " vertex " << i;
      ASSERT_EQ(packed.neighbour(c, i), plain[c].neighbour[i]) << "cell " << c << " neighbour " << i;
    }
    ASSERT_EQ(packed.bits(c), plain[c].bits) << "cell " << c;
  }
}

TEST(PackedCells, ReadsBackEveryFieldAtAnyWidth) {
  round_trip(1, 2, 1);                // one-bit fields
  round_trip(1000, 7, 2);             // 3-bit vertices, 10-bit neighbours
  round_trip(5000, 200000, 3);        // 18-bit vertices (a 1M scan's band), 13-bit neighbours
  round_trip(3, 0xffffffffu, 4);      // 32-bit vertices straddle words
}

TEST(PackedCells, TakesAsManyBitsAsTheLargestNumberNeeds) {
  EXPECT_EQ(PackedCells::bits_for(0), 1u);
  EXPECT_EQ(PackedCells::bits_for(1), 1u);
  EXPECT_EQ(PackedCells::bits_for(2), 1u);
  EXPECT_EQ(PackedCells::bits_for(3), 2u);
  EXPECT_EQ(PackedCells::bits_for(1u << 20), 20u);
  EXPECT_EQ(PackedCells::bits_for((1u << 20) + 1), 21u);
  EXPECT_EQ(PackedCells::bits_for(0xffffffffu), 32u);
  EXPECT_EQ(PackedCells::bits_for(std::uint64_t{1} << 32), 32u);
}

TEST(PackedCells, StartsWithEveryFieldZero) {
  const PackedCells packed(100, 1000);
  for (std::size_t c = 0; c < 100; ++c) {
    EXPECT_EQ(packed.bits(c), 0);
    for (int i = 0; i < 4; ++i) {
      EXPECT_EQ(packed.vertex(c, i), 0u);
      EXPECT_EQ(packed.neighbour(c, i), 0u);
    }
  }
}

}  // namespace
}  // namespace convect::test
