#include "convect/core/bubbles.hpp"

namespace convect::core {

bool in_bubble(Cell_handle c, const Convection& convection, std::size_t max_cells, std::vector<Cell_handle>& scratch) {
  constexpr std::uint16_t kBubble = Convection::kBubble, kLarge = Convection::kSealed;
  if (c->info().bits & kBubble) return true;
  if (max_cells == 0 || (c->info().bits & kLarge)) return false;
  auto role = [&](Cell_handle n) {
    if (convection.swept(n)) return RegionRole::outside;
    return (n->info().bits & kLarge) ? RegionRole::large : RegionRole::member;
  };
  const bool bubble = classify_region(c, max_cells, role, scratch) == RegionVerdict::bubble;
  for (Cell_handle m : scratch) m->info().bits |= bubble ? kBubble : kLarge;
  return bubble;
}

}  // namespace convect::core
