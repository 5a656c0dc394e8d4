// The eviction rebuild's cell room (cell_room.hpp) against what it promises: a container emptied
// cell by cell keeps its capacity and hands its slots out again first to last; a triangulation
// made on a loan of that room is CGAL's triangulation of its points, made in the room's slots, and
// the room comes back whole and empty; MadeCells gives back the cell of every rank, in as many
// runs as the cells' slots break into.
#include <gtest/gtest.h>

#include <algorithm>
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

  const std::vector<Vec3> points = random_in_cube(1500, 5);
  std::vector<core::Point> corners;
  for (const Vec3& p : points) corners.emplace_back(p.x, p.y, p.z);
  core::Delaunay lent;
  {
    const streaming::CellRoomLoan loan(&room, lent);
    lent.insert(corners.begin(), corners.end());
    ASSERT_TRUE(lent.is_valid());
    EXPECT_EQ(cells_by_corners(lent), cells_by_corners(core::Delaunay(corners.begin(), corners.end())));
    // Every cell in the room's slots but those of the lent triangulation's own first block (its
    // infinite vertex's cell came before the loan).
    std::size_t outside = 0;
    for (const core::Tds::Cell* s : slots(lent)) outside += !room_slots.count(s);
    EXPECT_LE(outside, first_block());
  }
  EXPECT_EQ(room.size(), 0u);
  EXPECT_EQ(lent.tds().cells().capacity(), 0u);
  EXPECT_GE(room.capacity(), capacity);
  EXPECT_LE(room.capacity(), capacity + first_block());
  // The room's slots come back with the lent triangulation's first block.
  std::size_t outside = 0;
  for (std::size_t k = 0; k < before.size(); ++k) outside += !room_slots.count(&*old.tds().create_cell());
  EXPECT_LE(outside, first_block());
  EXPECT_LE(room.capacity(), capacity + first_block());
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
