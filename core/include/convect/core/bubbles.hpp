#pragma once
// Bubbles: the small closed components SHRINK leaves beside the surface it finds.
//
// Where the evolving surface passes a sliver tetrahedron whose facets all satisfy the oriented
// Gabriel property, it flows around it (sweeping the cells below it too) and leaves it unswept,
// surrounded by swept cells: a closed component of a few triangles, touching the main surface at
// its vertices (paper 000 section 3.4's collapses that split the pseudo-surface). Measured on
// the shared datasets and on noisy scans, such regions hold one to four cells, while a sampled
// closed surface encloses many more. The default surface (not the raw result) drops every
// unswept region of at most `max_cells` cells: its facets are not written.
//
// A region is the set of unswept cells connected through their shared facets. The decision
// depends on the region alone, so the streaming engine takes it when the region is known, and
// both give the same triangles.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "convect/core/convection.hpp"

namespace convect::core {

/// The default largest bubble, in cells (chosen by measurement, see README "Default mode").
constexpr std::size_t kDefaultBubbleCells = 8;

/// What a neighbouring cell is to the region search.
enum class RegionRole {
  outside,    // swept: the region's boundary
  member,     // unswept and certainly never swept: counted and searched through
  undecided,  // may still be swept or destroyed (streaming)
  large,      // known to lie in a region of more than max_cells cells
};

enum class RegionVerdict { bubble, large, undecided };

/// Searches the region of `start` (a member) through member cells, at most max_cells + 1 of
/// them; `region` receives the members found. Large as soon as the count exceeds max_cells or a
/// large cell is met; otherwise undecided when an undecided cell was met, else a bubble.
template <class Role>
RegionVerdict classify_region(Cell_handle start, std::size_t max_cells, Role role, std::vector<Cell_handle>& region) {
  region.assign(1, start);
  bool undecided = false;
  for (std::size_t q = 0; q < region.size(); ++q) {
    for (int i = 0; i < 4; ++i) {
      Cell_handle n = region[q]->neighbor(i);
      switch (role(n)) {
        case RegionRole::outside:
          break;
        case RegionRole::large:
          return RegionVerdict::large;
        case RegionRole::undecided:
          undecided = true;
          break;
        case RegionRole::member:
          if (std::find(region.begin(), region.end(), n) != region.end()) break;
          region.push_back(n);
          if (region.size() > max_cells) return RegionVerdict::large;
          break;
      }
    }
  }
  return undecided ? RegionVerdict::undecided : RegionVerdict::bubble;
}

/// In-core (every cell final, SHRINK done): true when the unswept cell `c` lies in a bubble.
/// Marks the cells it classifies (Convection::kBubble, or Convection::kSealed for a large
/// region), so that a pass over a surface searches each region once, at O(max_cells^2).
bool in_bubble(Cell_handle c, const Convection& convection, std::size_t max_cells, std::vector<Cell_handle>& scratch);

}  // namespace convect::core
