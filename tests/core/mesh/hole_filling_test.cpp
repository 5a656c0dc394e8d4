// hole_fillers on a sheet with a square hole (the ring of bubble_sides_test's sheet): known
// triangulations of its polygon, and the holes it must leave open.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <set>

#include "convect/core/hole_filling.hpp"

namespace convect::core {
namespace {

// The hole's rim 0 1 2 3 around the origin, 2 raised so that the diagonal (1, 3) folds the quad
// less than (0, 2) does; the ring's outer rim 7 12 8 13 9 14 10 15 (8 edges); 11 and 16 off the
// sheet.
Vec3 position(std::uint32_t id) {
  switch (id) {
    case 0: return {-1, -1, 0};
    case 1: return {1, -1, 0};
    case 2: return {1, 1, 1.5};
    case 3: return {-1, 1, 0};
    case 7: return {-3, -3, 0};
    case 8: return {3, -3, 0};
    case 9: return {3, 3, 0};
    case 10: return {-3, 3, 0};
    case 12: return {0, -3, 0};
    case 13: return {3, 0, 0};
    case 14: return {0, 3, 0};
    case 15: return {-3, 0, 0};
    case 11: return {0, 0, 5};
    default: return {0, 0, -5};
  }
}

// Each side of the hole joined to the outer side facing it by three triangles.
const std::vector<IdTriangle> kRing{{7, 12, 0}, {12, 8, 1}, {12, 1, 0}, {8, 13, 1}, {13, 9, 2}, {13, 2, 1},
                                    {9, 14, 2}, {14, 10, 3}, {14, 3, 2}, {10, 15, 3}, {15, 7, 0}, {15, 0, 3}};

std::uint32_t none(std::uint32_t, std::uint32_t) { return 0; }

std::set<IdTriangle> sorted_set(std::vector<IdTriangle> triangles) {
  std::set<IdTriangle> out;
  for (IdTriangle& t : triangles) {
    std::sort(t.begin(), t.end());
    out.insert(t);
  }
  return out;
}

double total_area(const std::set<IdTriangle>& triangles) {
  double sum = 0;
  for (const IdTriangle& t : triangles) {
    const Vec3 a = position(t[0]), u = sub(position(t[1]), a), v = sub(position(t[2]), a);
    const Vec3 n{u.y * v.z - u.z * v.y, u.z * v.x - u.x * v.z, u.x * v.y - u.y * v.x};
    sum += 0.5 * norm(n);
  }
  return sum;
}

const std::set<IdTriangle> kBy13{{0, 1, 3}, {1, 2, 3}}, kBy02{{0, 1, 2}, {0, 2, 3}};

TEST(HoleFillers, TheHoleIsClosedByItsSmallerTriangulation) {
  ASSERT_LT(total_area(kBy13), total_area(kBy02));  // the definition's answer, by brute force
  EXPECT_EQ(sorted_set(hole_fillers(kRing, none, position, 24)), kBy13);  // the outer rim stays
}

TEST(HoleFillers, NeitherOrderNorOrientationMatters) {
  std::vector<IdTriangle> ring = kRing;
  std::mt19937 random(3);
  for (int round = 0; round < 4; ++round) {
    std::shuffle(ring.begin(), ring.end(), random);
    for (IdTriangle& t : ring) std::swap(t[1], t[2]);
    EXPECT_EQ(sorted_set(hole_fillers(ring, none, position, 24)), kBy13);
  }
}

TEST(HoleFillers, ADiagonalThatIsAnEdgeOfTheSheetIsNotUsed) {
  // A closed tetrahedron on 1, 3, 11, 13, joined to the ring along (1, 13) (no new free edge), has
  // the edge (1, 3): the hole takes (0, 2). The same tetrahedron as a sheet of its own (on 16
  // instead of 13) does not count: components are taken apart.
  std::vector<IdTriangle> sheets = kRing;
  sheets.insert(sheets.end(), {{1, 3, 11}, {3, 1, 13}, {1, 11, 13}, {3, 13, 11}});
  EXPECT_EQ(sorted_set(hole_fillers(sheets, none, position, 24)), kBy02);
  sheets = kRing;
  sheets.insert(sheets.end(), {{1, 3, 11}, {3, 1, 16}, {1, 11, 16}, {3, 16, 11}});
  EXPECT_EQ(sorted_set(hole_fillers(sheets, none, position, 24)), kBy13);
}

TEST(HoleFillers, HolesLargerThanTheLimitStayOpen) {
  EXPECT_TRUE(hole_fillers(kRing, none, position, 3).empty());
  EXPECT_EQ(hole_fillers(kRing, none, position, 4).size(), 2u);
  EXPECT_TRUE(hole_fillers(kRing, none, position, 0).empty());
}

TEST(HoleFillers, ASheetsRimIsNoHole) {
  // A lone triangle, and an annulus whose two loops are as long.
  EXPECT_TRUE(hole_fillers({{0, 1, 3}}, none, position, 24).empty());
  const std::vector<IdTriangle> annulus{{7, 8, 0}, {8, 1, 0}, {8, 9, 1}, {9, 2, 1},
                                        {9, 10, 2}, {10, 3, 2}, {10, 7, 3}, {7, 0, 3}};
  EXPECT_TRUE(hole_fillers(annulus, none, position, 24).empty());
}

TEST(HoleFillers, AnEdgeWithAnotherTriangleIsNoFreeEdge) {
  // The result has another triangle on (0, 1): the rest of the inner rim is a path, no hole.
  auto others = [](std::uint32_t a, std::uint32_t b) { return std::min(a, b) == 0 && std::max(a, b) == 1 ? 1u : 0u; };
  EXPECT_TRUE(hole_fillers(kRing, others, position, 24).empty());
}

TEST(HoleFillers, AHoleTouchingTheRimAtAVertexIsClosed) {
  // Without the triangle (12, 1, 0) the hole 12 1 2 3 0 reaches the outer rim at vertex 12, where
  // two fans of the sheet meet: its pentagon is closed by one of its five triangulations (each
  // the fan of one corner) of least area, by brute force (two tie: four of its corners are flat).
  std::vector<IdTriangle> ring = kRing;
  ring.erase(std::find(ring.begin(), ring.end(), IdTriangle{12, 1, 0}));
  const std::vector<std::uint32_t> pentagon{12, 1, 2, 3, 0};
  std::vector<std::set<IdTriangle>> triangulations;
  double least = 1e300;
  for (std::size_t i = 0; i < 5; ++i) {
    std::vector<IdTriangle> fan;
    for (std::size_t k = 1; k < 4; ++k) fan.push_back({pentagon[i], pentagon[(i + k) % 5], pentagon[(i + k + 1) % 5]});
    triangulations.push_back(sorted_set(fan));
    least = std::min(least, total_area(triangulations.back()));
  }
  const std::set<IdTriangle> fill = sorted_set(hole_fillers(ring, none, position, 24));
  EXPECT_NE(std::find(triangulations.begin(), triangulations.end(), fill), triangulations.end());
  EXPECT_NEAR(total_area(fill), least, 1e-12);
  EXPECT_TRUE(hole_fillers(ring, none, position, 4).empty());  // five edges: over the limit
}

// A 5 x 5 grid of unit squares (vertex 6 i + j at (i, j), slightly bent), each square cut along
// alternate diagonals, so that the eight triangles around vertex 14 = (2, 2) each have an edge
// with it, without the triangles `holes`.
Vec3 grid_position(std::uint32_t id) { return {double(id / 6), double(id % 6), 0.01 * (id % 6) * (id / 6)}; }

std::vector<IdTriangle> grid_without(const std::set<IdTriangle>& holes) {
  std::vector<IdTriangle> out;
  for (std::uint32_t i = 0; i < 5; ++i)
    for (std::uint32_t j = 0; j < 5; ++j) {
      const std::uint32_t a = 6 * i + j, b = a + 6, c = b + 1, d = a + 1;
      const std::vector<IdTriangle> square = (i + j) % 2 == 0 ? std::vector<IdTriangle>{{a, b, c}, {a, c, d}}
                                                               : std::vector<IdTriangle>{{a, b, d}, {b, c, d}};
      for (const IdTriangle& t : square)
        if (holes.count(t) == 0) out.push_back(t);
    }
  return out;
}

// The squares (1, 1) and (2, 2), touching at vertex 14.
std::vector<IdTriangle> grid_with_touching_holes() {
  return grid_without({{7, 13, 14}, {7, 14, 8}, {14, 20, 21}, {14, 21, 15}});
}

TEST(HoleFillers, TwoHolesTouchingAtAVertexAreBothClosed) {
  // Each hole is closed by two triangles of its own corners, after which the only free edges left
  // are the grid's 20 rim edges; shuffled and with triangles reversed, the same.
  std::vector<IdTriangle> grid = grid_with_touching_holes();
  const std::set<IdTriangle> fill = sorted_set(hole_fillers(grid, none, grid_position, 24));
  ASSERT_EQ(fill.size(), 4u);
  const std::set<std::uint32_t> first{7, 13, 14, 8}, second{14, 20, 21, 15};
  int in_first = 0, in_second = 0;
  for (const IdTriangle& t : fill) {
    in_first += std::all_of(t.begin(), t.end(), [&](std::uint32_t v) { return first.count(v) != 0; });
    in_second += std::all_of(t.begin(), t.end(), [&](std::uint32_t v) { return second.count(v) != 0; });
  }
  EXPECT_EQ(in_first, 2);
  EXPECT_EQ(in_second, 2);
  std::vector<IdTriangle> closed = grid;
  closed.insert(closed.end(), fill.begin(), fill.end());
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> uses;
  for (const IdTriangle& t : closed)
    for (int k = 0; k < 3; ++k) ++uses[std::minmax(t[k], t[(k + 1) % 3])];
  int free_edges = 0;
  for (const auto& [edge, count] : uses) {
    const auto on_rim = [](std::uint32_t v) { return v / 6 == 0 || v / 6 == 5 || v % 6 == 0 || v % 6 == 5; };
    EXPECT_TRUE(count == 2 || (count == 1 && on_rim(edge.first) && on_rim(edge.second)));
    free_edges += count == 1;
  }
  EXPECT_EQ(free_edges, 20);
  std::mt19937 random(5);
  for (int round = 0; round < 4; ++round) {
    std::shuffle(grid.begin(), grid.end(), random);
    for (IdTriangle& t : grid)
      if (random() % 2) std::swap(t[1], t[2]);
    EXPECT_EQ(sorted_set(hole_fillers(grid, none, grid_position, 24)), fill);
  }
}

// A Moebius band of 12 columns by 4 rows of squares (vertex 5 c + r, r from 0 to 4 across it;
// column 12 is column 0 turned over), without two inner squares that touch at vertex 5 * 3 + 2.
Vec3 band_position(std::uint32_t id) {
  const double u = 2 * M_PI * (id / 5) / 12, v = (id % 5) / 4.0 - 0.5;
  return {(1 + v / 2 * std::cos(u / 2)) * std::cos(u), (1 + v / 2 * std::cos(u / 2)) * std::sin(u), v / 2 * std::sin(u / 2)};
}

std::vector<IdTriangle> moebius_band_with_touching_holes() {
  auto id = [](std::uint32_t c, std::uint32_t r) { return c < 12 ? 5 * c + r : 4 - r; };
  std::vector<IdTriangle> out;
  for (std::uint32_t c = 0; c < 12; ++c)
    for (std::uint32_t r = 0; r < 4; ++r) {
      if ((c == 2 && r == 1) || (c == 3 && r == 2)) continue;
      out.push_back({id(c, r), id(c + 1, r), id(c + 1, r + 1)});
      out.push_back({id(c, r), id(c + 1, r + 1), id(c, r + 1)});
    }
  return out;
}

TEST(HoleFillers, ABandThatCannotBeOrientedGivesTheSameFillersInAnyOrder) {
  // Touching holes are told apart by the sheet's orientation, which a Moebius band has only
  // away from one seam: where that seam falls must depend on the triangles alone.
  std::vector<IdTriangle> band = moebius_band_with_touching_holes();
  const std::set<IdTriangle> fill = sorted_set(hole_fillers(band, none, band_position, 24));
  EXPECT_EQ(fill.size(), 4u);
  std::mt19937 random(9);
  for (int round = 0; round < 8; ++round) {
    std::shuffle(band.begin(), band.end(), random);
    for (IdTriangle& t : band) {
      std::rotate(t.begin(), t.begin() + random() % 3, t.end());
      if (random() % 2) std::swap(t[1], t[2]);
    }
    EXPECT_EQ(sorted_set(hole_fillers(band, none, band_position, 24)), fill) << round;
  }
}

TEST(HoleFillers, ThreeHolesAtAVertexStayOpen) {
  // Triangles of the grid missing around vertex 14: two of them are two holes touching there,
  // each closed by its own triangle; with a third, which gap is which hole is no longer told by
  // the orientation, and none is closed.
  const IdTriangle first{7, 14, 8}, second{14, 21, 15}, third{19, 20, 14};
  EXPECT_EQ(sorted_set(hole_fillers(grid_without({first, second}), none, grid_position, 24)),
            sorted_set({first, second}));
  EXPECT_TRUE(hole_fillers(grid_without({first, second, third}), none, grid_position, 24).empty());
}

}  // namespace
}  // namespace convect::core
