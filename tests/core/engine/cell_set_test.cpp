// core::CellSet against std::set over the cells of a triangulation: searches of every size, one
// after another in the same set (emptied in constant time), growing past its first table.
#include <gtest/gtest.h>

#include <random>
#include <set>

#include "convect/core/cell_set.hpp"
#include "convect/core/delaunay_insertion.hpp"
#include "test_points.hpp"

namespace convect::test {
namespace {

TEST(CellSet, AgreesWithAStandardSetOverManySearches) {
  core::Delaunay dt;
  core::insert_points(dt, random_in_cube(2000, 7), nullptr, 0, nullptr, {});
  std::vector<core::Cell_handle> cells;
  for (auto c = dt.all_cells_begin(); c != dt.all_cells_end(); ++c) cells.push_back(c);
  ASSERT_GT(cells.size(), 4000u);
  std::mt19937 rng(3);
  core::CellSet set;
  for (std::size_t search = 0; search < 200; ++search) {
    set.clear();
    std::set<const void*> reference;
    // Sizes from a few cells to more than the whole triangulation (repeats included).
    const std::size_t inserts = search % 50 == 49 ? 3 * cells.size() : 1 + rng() % 300;
    for (std::size_t k = 0; k < inserts; ++k) {
      const core::Cell_handle c = cells[rng() % cells.size()];
      ASSERT_EQ(set.insert(c), reference.insert(&*c).second) << "search " << search << ", insert " << k;
    }
  }
}

}  // namespace
}  // namespace convect::test
