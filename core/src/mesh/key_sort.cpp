#include "convect/core/key_sort.hpp"

#include <array>
#include <numeric>
#include <utility>

namespace convect::core {

std::vector<std::uint32_t> sort_keys(std::vector<std::uint64_t>& keys) {
  constexpr int kDigits = 8;
  const std::size_t n = keys.size();
  std::vector<std::uint32_t> order(n);
  std::iota(order.begin(), order.end(), 0u);
  // Every digit's histogram in one read.
  std::vector<std::array<std::size_t, 256>> counts(kDigits, std::array<std::size_t, 256>{});
  for (std::uint64_t key : keys)
    for (int d = 0; d < kDigits; ++d) ++counts[d][(key >> (8 * d)) & 0xff];
  std::vector<std::uint64_t> next_keys(n);
  std::vector<std::uint32_t> next_order(n);
  for (int d = 0; d < kDigits; ++d) {
    std::array<std::size_t, 256>& at = counts[d];
    if (n == 0 || at[(keys[0] >> (8 * d)) & 0xff] == n) continue;  // one digit for all: in order already
    std::size_t sum = 0;
    for (std::size_t& c : at) sum += std::exchange(c, sum);
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t p = at[(keys[i] >> (8 * d)) & 0xff]++;
      next_keys[p] = keys[i];
      next_order[p] = order[i];
    }
    keys.swap(next_keys);
    order.swap(next_order);
  }
  return order;
}

}  // namespace convect::core
