// hole_fillers on a sheet with a square hole (the ring of bubble_sides_test's sheet): known
// triangulations of its polygon, and the holes it must leave open.
#include <gtest/gtest.h>

#include <algorithm>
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

TEST(HoleFillers, AHoleTouchingTheRimStaysOpen) {
  // Without the triangle (12, 1, 0) the hole reaches the outer rim at vertex 12: its four free
  // edges join hole and rim into one piece, no simple cycle.
  std::vector<IdTriangle> ring = kRing;
  ring.erase(std::find(ring.begin(), ring.end(), IdTriangle{12, 1, 0}));
  EXPECT_TRUE(hole_fillers(ring, none, position, 24).empty());
}

}  // namespace
}  // namespace convect::core
