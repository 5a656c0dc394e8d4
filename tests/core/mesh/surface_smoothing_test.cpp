// The smoothing's plane fit against planes with known middles, and its guard against the
// definition: no triangle turns over, whatever the targets.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "convect/core/surface_smoothing.hpp"
#include "core/mesh/test_meshes.hpp"

namespace convect::core {
namespace {

/// An 8 x 8 grid in the plane z = 0, its samples alternately 0.1 above and below it.
std::vector<Vec3> checkerboard_band() {
  std::vector<Vec3> points;
  for (int i = 0; i < 8; ++i)
    for (int j = 0; j < 8; ++j) points.push_back({double(i), double(j), (i + j) % 2 ? 0.1 : -0.1});
  return points;
}

/// Rotation about the axis (1, 2, 3) by 0.7 radians.
Vec3 rotate(const Vec3& p) {
  const Vec3 a = scale({1, 2, 3}, 1 / std::sqrt(14.0));
  const double c = std::cos(0.7), s = std::sin(0.7);
  return add(add(scale(p, c), scale(cross(a, p), s)), scale(a, dot(a, p) * (1 - c)));
}

void expect_near(const Vec3& a, const Vec3& b, double tolerance) {
  EXPECT_NEAR(a.x, b.x, tolerance);
  EXPECT_NEAR(a.y, b.y, tolerance);
  EXPECT_NEAR(a.z, b.z, tolerance);
}

TEST(SurfaceSmoothing, PlaneFitGoesToTheMiddleOfTheBand) {
  const std::vector<Vec3> band = checkerboard_band();
  expect_near(plane_fit_projection({3.2, 4.1, 0.7}, band), {3.2, 4.1, 0}, 1e-12);
  std::vector<Vec3> turned;
  for (const Vec3& p : band) turned.push_back(rotate(p));
  expect_near(plane_fit_projection(rotate({3.2, 4.1, -0.4}), turned), rotate({3.2, 4.1, 0}), 1e-9);
}

TEST(SurfaceSmoothing, PlaneFitLeavesAVertexWhereNoPlaneIsDefined) {
  const Vec3 v{0.3, 0.2, 0.1};
  EXPECT_EQ(plane_fit_projection(v, {{0, 0, 0}, {1, 0, 0}}), v);                        // two points
  EXPECT_EQ(plane_fit_projection(v, {{0, 0, 0}, {1, 1, 1}, {2, 2, 2}, {3, 3, 3}}), v);  // a line
  EXPECT_EQ(plane_fit_projection(v, {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}}), v);  // a ball
}

TEST(SurfaceSmoothing, NearestWithinStopsAtTheRadius) {
  std::vector<KNearest::Coords> line;
  for (int i = 0; i < 10; ++i) line.push_back({double(i), 0, 0});
  const KNearest tree(line);
  EXPECT_EQ(nearest_within({&tree}, {4, 0, 0}, 5, 1.0), (std::vector<Vec3>{{4, 0, 0}, {3, 0, 0}, {5, 0, 0}}));  // 1 included
  EXPECT_EQ(nearest_within({&tree}, {4, 0, 0}, 2, 9.0).size(), 2u);  // k first
  EXPECT_TRUE(nearest_within({&tree}, {4, 0, 0.5}, 5, 0.4).empty());
}

TEST(SurfaceSmoothing, NearestWithinSeveralTreesIsThatOfTheirUnion) {
  // Random points split into three trees, ties included (a grid): the same points, in the same
  // order, as from one tree of them all.
  std::mt19937 random(3);
  std::uniform_int_distribution<int> cell(0, 6);
  std::vector<std::vector<KNearest::Coords>> parts(3);
  std::vector<KNearest::Coords> all;
  for (int i = 0; i < 300; ++i) {
    const KNearest::Coords p{double(cell(random)), double(cell(random)), double(i % 3 == 0 ? cell(random) : i)};
    if (std::find(all.begin(), all.end(), p) != all.end()) continue;
    all.push_back(p);
    parts[i % 3].push_back(p);
  }
  const KNearest one(all), a(parts[0]), b(parts[1]), c(parts[2]);
  for (const KNearest::Coords& p : all) {
    const Vec3 v{p[0] + 0.25, p[1], p[2]};
    EXPECT_EQ(nearest_within({&a, &b, &c}, v, 24, 3.0), nearest_within({&one}, v, 24, 3.0));
  }
}

/// Vertex 0 at the origin and 1-4 around it in the plane z = 0, four triangles facing +z.
struct Pyramid {
  std::vector<Vec3> before{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {-1, 0, 0}, {0, -1, 0}};
  std::vector<Vec3> target = before;
  std::vector<Triangle> fan{{0, 1, 2}, {0, 2, 3}, {0, 3, 4}, {0, 4, 1}};
  bool may_move(std::uint32_t v, Corner others) const {
    return core::may_move(v, fan, [&](std::uint32_t i) { return before[i]; }, [&](std::uint32_t i) { return target[i]; },
                          [&](std::uint32_t) { return others; });
  }
};

TEST(SurfaceSmoothing, AMoveThatTurnsATriangleOverIsRefused) {
  Pyramid p;
  p.target[0] = {0.2, 0.1, 0.5};  // up and aside: every triangle still faces up
  EXPECT_TRUE(p.may_move(0, Corner::either));
  p.target[0] = {1.5, 0.2, 0};  // past vertex 1: triangles (0, 2, 3) and (0, 3, 4) face down
  EXPECT_FALSE(p.may_move(0, Corner::either));
}

TEST(SurfaceSmoothing, ANeighbourStillUndecidedCountsBothWays) {
  Pyramid p;
  p.target[0] = {0.5, 0, 0};
  p.target[1] = {0.2, 0, 0};  // with both moved, (0, 1, 2) faces down
  EXPECT_TRUE(p.may_move(0, Corner::before));
  EXPECT_FALSE(p.may_move(0, Corner::target));
  EXPECT_FALSE(p.may_move(0, Corner::either));
}

TEST(SurfaceSmoothing, ATriangleWithoutAreaNeverLetsItsVerticesMove) {
  const std::vector<Vec3> before{{0, 0, 0}, {1, 0, 0}, {2, 0, 0}};
  EXPECT_FALSE(may_move(0, {{0, 1, 2}}, [&](std::uint32_t i) { return before[i]; },
                        [&](std::uint32_t i) { return i == 0 ? Vec3{0, 1, 0} : before[i]; },
                        [](std::uint32_t) { return Corner::either; }));
}

TEST(SurfaceSmoothing, ANoisyHeightFieldIsFlattened) {
  // Flattening a height field turns no triangle over (each still faces up): every vertex moves.
  const int n = 12;
  std::mt19937 random(5);
  std::uniform_real_distribution<double> height(-0.2, 0.2);
  std::vector<Vec3> positions;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) positions.push_back({double(i), double(j), height(random)});
  std::vector<Triangle> triangles;
  auto id = [&](int i, int j) { return static_cast<std::uint32_t>(i * n + j); };
  for (int i = 0; i + 1 < n; ++i)
    for (int j = 0; j + 1 < n; ++j) {
      triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  const std::vector<Vec3> before = positions;
  const SmoothingCounts counts = smooth_vertices(triangles, [&](std::uint32_t v) { return Vec3{before[v].x, before[v].y, 0}; }, positions);
  EXPECT_EQ(counts.moved, std::uint64_t(n * n));
  EXPECT_EQ(counts.held, 0u);
  for (const Vec3& p : positions) EXPECT_EQ(p.z, 0);
}

TEST(SurfaceSmoothing, TheSecondPassMovesWhatAFirstPassMoverMadeSafe) {
  // v = 0 can move only once b = 1 has: with b where it is, v's move turns the triangle over;
  // b's move is safe either way.
  const std::vector<Vec3> before{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  const std::vector<Vec3> goal{{0.8, 0.8, 0}, {2, 2, 0}, {0, 1, 0}};
  std::vector<Vec3> positions = before;
  const SmoothingCounts counts = smooth_vertices({{0, 1, 2}}, [&](std::uint32_t v) { return goal[v]; }, positions);
  EXPECT_EQ(counts.moved, 2u);
  EXPECT_EQ(counts.held, 0u);
  EXPECT_EQ(positions, goal);
}

TEST(SurfaceSmoothing, NoTriangleTurnsOverWhateverTheTargets) {
  const Mesh torus = grid_torus(24, 16);  // edges about 0.12 to 0.26 long
  for (unsigned seed = 1; seed <= 5; ++seed) {
    std::mt19937 random(seed);
    std::normal_distribution<double> shift(0, 0.1);
    std::vector<Vec3> goal;
    for (const Vec3& v : torus.vertices) goal.push_back(add(v, {shift(random), shift(random), shift(random)}));
    std::vector<Vec3> positions = torus.vertices;
    const SmoothingCounts counts = smooth_vertices(torus.triangles, [&](std::uint32_t v) { return goal[v]; }, positions);
    EXPECT_GT(counts.moved, 0u);
    EXPECT_GT(counts.held, 0u);
    EXPECT_EQ(counts.moved + counts.held, torus.vertices.size());
    for (std::size_t v = 0; v < positions.size(); ++v)
      EXPECT_TRUE(positions[v] == goal[v] || positions[v] == torus.vertices[v]) << "vertex " << v;
    for (const Triangle& t : torus.triangles) {
      auto area = [&](const std::vector<Vec3>& p) { return cross(sub(p[t[1]], p[t[0]]), sub(p[t[2]], p[t[0]])); };
      EXPECT_GT(dot(area(torus.vertices), area(positions)), 0) << "seed " << seed;
    }
  }
}

}  // namespace
}  // namespace convect::core
