// bubble_sides on a sheet with a square hole and a bubble whose equator is the hole's rim: an
// octahedron over the square, its lower half subdivided so that the two halves differ in size.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <set>

#include "convect/core/bubble_sides.hpp"

namespace convect::core {
namespace {

// Vertices: the hole's rim 0 1 2 3 (counter-clockwise seen from above), the bubble's top 4 and
// bottom 5, a point 6 inside the lower triangle (1, 0, 5), the sheet's outer square 7 8 9 10.
const std::vector<IdTriangle> kUpper{{0, 1, 4}, {1, 2, 4}, {2, 3, 4}, {3, 0, 4}};
const std::vector<IdTriangle> kLower{{1, 0, 6}, {0, 5, 6}, {5, 1, 6}, {2, 1, 5}, {3, 2, 5}, {0, 3, 5}};
// The ring between the rim and the outer square, oriented upward.
const std::vector<IdTriangle> kSheet{{7, 8, 0}, {8, 1, 0}, {8, 9, 1}, {9, 2, 1},
                                     {9, 10, 2}, {10, 3, 2}, {10, 7, 3}, {7, 0, 3}};

std::vector<IdTriangle> bubble() {
  std::vector<IdTriangle> b = kUpper;
  b.insert(b.end(), kLower.begin(), kLower.end());
  return b;
}

std::set<IdTriangle> chosen(const std::vector<IdTriangle>& sheets, const std::vector<IdTriangle>& bubbles) {
  std::set<IdTriangle> out;
  for (std::uint32_t i : bubble_sides(sheets, bubbles)) out.insert(bubbles.at(i));
  return out;
}

TEST(BubbleSides, TheSmallerSideFillsTheHole) {
  EXPECT_EQ(chosen(kSheet, bubble()), std::set<IdTriangle>(kUpper.begin(), kUpper.end()));
}

TEST(BubbleSides, TheChoiceIgnoresTheOrderOfTheTriangles) {
  std::vector<IdTriangle> b = bubble(), s = kSheet;
  std::mt19937 random(5);
  for (int round = 0; round < 5; ++round) {
    std::shuffle(b.begin(), b.end(), random);
    std::shuffle(s.begin(), s.end(), random);
    EXPECT_EQ(chosen(s, b), std::set<IdTriangle>(kUpper.begin(), kUpper.end()));
  }
}

TEST(BubbleSides, OnATieTheSideWithTheSmallestTriangleFills) {
  // The plain octahedron: both halves have four triangles; sorted, the upper one's smallest is
  // (0, 1, 4), the lower one's (0, 1, 5). With the top renamed 11, the lower half wins.
  const std::vector<IdTriangle> lower{{1, 0, 5}, {2, 1, 5}, {3, 2, 5}, {0, 3, 5}};
  std::vector<IdTriangle> b = kUpper;
  b.insert(b.end(), lower.begin(), lower.end());
  EXPECT_EQ(chosen(kSheet, b), std::set<IdTriangle>(kUpper.begin(), kUpper.end()));
  for (IdTriangle& t : b) std::replace(t.begin(), t.end(), 4u, 11u);
  EXPECT_EQ(chosen(kSheet, b), std::set<IdTriangle>(lower.begin(), lower.end()));
}

TEST(BubbleSides, ABubbleOffTheSheetsIsNotWritten) {
  EXPECT_TRUE(bubble_sides({}, bubble()).empty());
  EXPECT_TRUE(bubble_sides({{7, 8, 9}}, bubble()).empty());
}

TEST(BubbleSides, ARimThatDoesNotCutTheBubbleInTwoWritesNothing) {
  // Only two sheet facets reach the bubble, along the rim edges (0, 1) and (1, 2): cut there it
  // stays in one piece.
  EXPECT_TRUE(bubble_sides({{8, 1, 0}, {9, 2, 1}}, bubble()).empty());
}

TEST(BubbleSides, AnOpenBubbleIsNotWritten) {
  // Without its triangle (3, 0, 4) the bubble has edges with one triangle.
  std::vector<IdTriangle> b = bubble();
  b.erase(b.begin() + 3);
  EXPECT_TRUE(bubble_sides(kSheet, b).empty());
}

TEST(BubbleSides, EdgeUsesCountTheTrianglesOnEachEdge) {
  const auto uses = edge_uses(bubble());
  EXPECT_EQ(uses.size(), 15u);  // an octahedron's 12 edges and the 3 of the subdivision
  for (const auto& [key, count] : uses) EXPECT_EQ(count, 2u) << key;
  EXPECT_EQ(edge_uses(kSheet).at(edge_key(0, 8)), 2u);
  EXPECT_EQ(edge_uses(kSheet).at(edge_key(7, 8)), 1u);
}

}  // namespace
}  // namespace convect::core
