// The eviction rebuild's cell room (cell_room.hpp) against what it promises: a container emptied
// cell by cell keeps its capacity and hands its slots out again first to last; a triangulation
// made on a loan of that room is CGAL's triangulation of its points, made in the room's free
// slots, and the room comes back whole with the cells it kept untouched; MadeCells gives back the
// cell of every rank, in as many runs as the cells' slots break into, and tells its own slots.
#include <gtest/gtest.h>

#include <algorithm>
#include <optional>
#include <random>
#include <set>
#include <vector>

#include "../core/engine/test_points.hpp"
#include "cell_room.hpp"

namespace convect::test {
namespace {

using streaming::CellRoom;

/// The cells' slots in the container's order.
std::vector<const core::Tds::Cell*> slots(const core::Delaunay& dt) {
  std::vector<const core::Tds::Cell*> s;
  for (auto c = dt.tds().cells().begin(); c != dt.tds().cells().end(); ++c) s.push_back(&*c);
  return s;
}

/// The room of a triangulation's first block, which it makes with its infinite vertex.
std::size_t first_block() { return core::Delaunay().tds().cells().capacity(); }

core::Delaunay triangulation(const std::vector<Vec3>& points) {
  core::Delaunay dt;
  for (const Vec3& p : points) dt.insert(core::Point(p.x, p.y, p.z));
  return dt;
}

std::set<std::set<core::Point>> cells_by_corners(const core::Delaunay& t) {
  std::set<std::set<core::Point>> cells;
  for (auto c = t.finite_cells_begin(); c != t.finite_cells_end(); ++c) {
    std::set<core::Point> corners;
    for (int i = 0; i < 4; ++i) corners.insert(c->vertex(i)->point());
    cells.insert(corners);
  }
  return cells;
}

TEST(CellRoom, EmptiedCellByCellKeepsItsRoomAndGivesTheSlotsBackInOrder) {
  core::Delaunay dt = triangulation(random_in_cube(2000, 3));
  const std::vector<const core::Tds::Cell*> before = slots(dt);
  const std::size_t capacity = dt.tds().cells().capacity();
  streaming::empty_keeping_room(dt.tds().cells());
  EXPECT_EQ(dt.tds().cells().size(), 0u);
  EXPECT_EQ(dt.tds().cells().capacity(), capacity);
  for (std::size_t k = 0; k < before.size(); ++k) ASSERT_EQ(&*dt.tds().create_cell(), before[k]) << "slot " << k;
  EXPECT_EQ(dt.tds().cells().capacity(), capacity);  // no new block
}

TEST(CellRoom, ATriangulationOnLoanIsMadeInTheRoomAndGivesItBack) {
  core::Delaunay old = triangulation(random_in_cube(3000, 4));
  const std::vector<const core::Tds::Cell*> before = slots(old);
  const std::set<const core::Tds::Cell*> room_slots(before.begin(), before.end());
  const std::size_t capacity = old.tds().cells().capacity();
  CellRoom& room = old.tds().cells();
  streaming::empty_keeping_room(room);
  // Cells the room keeps through the loan, as the kept cells of a rebuild (with states to check).
  streaming::MadeCells foreign;
  for (std::uint16_t k = 0; k < 500; ++k) {
    core::Cell_handle c = old.tds().create_cell();
    c->info().bits = k;
    foreign.add(c);
  }
  foreign.index();

  const std::vector<Vec3> points = random_in_cube(1500, 5);
  std::vector<core::Point> corners;
  for (const Vec3& p : points) corners.emplace_back(p.x, p.y, p.z);
  core::Delaunay lent;
  {
    std::optional<streaming::CellRoomLoan> loan;
    for (const core::Point& p : corners) {
      lent.insert(p);
      if (!loan && lent.dimension() == 3) loan.emplace(room, lent, foreign);
    }
    ASSERT_TRUE(loan);
    // Its own cells are CGAL's triangulation of its points, all in the room's slots but those of
    // its own first block (made with its infinite vertex, before the loan).
    std::set<std::set<core::Point>> own;
    std::size_t outside = 0, listed = 0;
    for (auto c = lent.tds().cells().begin(); c != lent.tds().cells().end(); ++c) {
      if (!loan->own(c)) continue;
      ++listed;
      outside += !room_slots.count(&*c);
      if (lent.is_infinite(c)) continue;
      std::set<core::Point> cell;
      for (int i = 0; i < 4; ++i) cell.insert(c->vertex(i)->point());
      own.insert(cell);
    }
    EXPECT_EQ(own, cells_by_corners(core::Delaunay(corners.begin(), corners.end())));
    EXPECT_EQ(listed + foreign.size(), lent.tds().cells().size());
    EXPECT_LE(outside, first_block());
  }
  EXPECT_EQ(room.size(), foreign.size());
  EXPECT_EQ(lent.tds().cells().capacity(), 0u);
  EXPECT_GE(room.capacity(), capacity);
  for (std::uint32_t r = 0; r < foreign.size(); ++r) ASSERT_EQ(foreign.at(r)->info().bits, r) << "cell " << r;
  // The room's free slots come back with the lent triangulation's first block.
  std::size_t outside = 0;
  for (std::size_t k = foreign.size(); k < before.size(); ++k) outside += !room_slots.count(&*old.tds().create_cell());
  EXPECT_LE(outside, first_block());
  EXPECT_LE(room.capacity(), capacity + first_block());
}

TEST(CellRoom, MadeCellsHoldTheirOwnSlotsAlone) {
  core::Delaunay dt = triangulation(random_in_cube(500, 8));
  std::vector<core::Cell_handle> all;
  for (auto c = dt.tds().cells().begin(); c != dt.tds().cells().end(); ++c) all.push_back(c);
  streaming::MadeCells every_other;
  for (std::size_t k = 0; k < all.size(); k += 2) every_other.add(all[k]);
  every_other.index();
  for (std::size_t k = 0; k < all.size(); ++k) EXPECT_EQ(every_other.holds(&*all[k]), k % 2 == 0) << "cell " << k;
  const core::Delaunay other = triangulation(random_in_cube(50, 9));
  EXPECT_FALSE(every_other.holds(&*other.infinite_cell()));
}

TEST(CellRoom, MadeCellsGiveBackTheCellOfEachRank) {
  core::Delaunay dt = triangulation(random_in_cube(2000, 6));
  std::vector<core::Cell_handle> made;
  for (auto c = dt.tds().cells().begin(); c != dt.tds().cells().end(); ++c) made.push_back(c);
  // In the container's order: a run per block.
  streaming::MadeCells in_order;
  for (core::Cell_handle c : made) in_order.add(c);
  in_order.index();
  ASSERT_EQ(in_order.size(), made.size());
  EXPECT_LT(in_order.runs(), made.size() / 20);
  for (std::uint32_t r = 0; r < made.size(); ++r) ASSERT_TRUE(in_order.at(r) == made[r]) << "rank " << r;
  // In any order: a run per break.
  std::shuffle(made.begin(), made.end(), std::mt19937(7));
  streaming::MadeCells shuffled;
  for (core::Cell_handle c : made) shuffled.add(c);
  shuffled.index();
  EXPECT_GT(shuffled.runs(), made.size() / 2);
  for (std::uint32_t r = 0; r < made.size(); ++r) ASSERT_TRUE(shuffled.at(r) == made[r]) << "rank " << r;
}

}  // namespace
}  // namespace convect::test
