// HoleRefill against the definition of removing vertices from a Delaunay triangulation: the result
// is a valid triangulation with the cells of the Delaunay triangulation of the points that stay
// (built afresh by CGAL to compare), every cell away from the hole keeps its handle and its state,
// and the fillers start fresh. When the refill refuses, nothing has changed.
#include <gtest/gtest.h>

#include <functional>
#include <map>
#include <random>
#include <set>

#include "../core/engine/test_points.hpp"
#include "hole_refill.hpp"

namespace convect::test {
namespace {

constexpr std::uint8_t kGoing = 32;
constexpr std::uint16_t kMark = 1u << 11;

using Ids = std::set<std::uint32_t>;
constexpr std::uint32_t kInfinite = std::numeric_limits<std::uint32_t>::max() - 1;

Ids ids_of(const core::Delaunay& dt, core::Cell_handle c) {
  Ids ids;
  for (int i = 0; i < 4; ++i) ids.insert(dt.is_infinite(c->vertex(i)) ? kInfinite : c->vertex(i)->info().id);
  return ids;
}

std::set<Ids> cells_of(const core::Delaunay& dt) {
  std::set<Ids> cells;
  for (auto c = dt.all_cells_begin(); c != dt.all_cells_end(); ++c) cells.insert(ids_of(dt, c));
  return cells;
}

core::Delaunay triangulate(const std::vector<Vec3>& points, const std::function<bool(std::uint32_t)>& keep) {
  core::Delaunay dt;
  for (std::uint32_t i = 0; i < points.size(); ++i) {
    if (!keep(i)) continue;
    core::Vertex_handle v = dt.insert(core::Point(points[i].x, points[i].y, points[i].z));
    v->info().id = i;
  }
  return dt;
}

/// Every cell, by its vertex ids, with its state; the states random.
std::map<core::Cell_handle, std::pair<Ids, std::uint16_t>> give_states(core::Delaunay& dt, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> bits(0, 0xffff);
  std::map<core::Cell_handle, std::pair<Ids, std::uint16_t>> before;
  for (auto c = dt.all_cells_begin(); c != dt.all_cells_end(); ++c) {
    c->info().bits = std::uint16_t(bits(rng)) & ~kMark & ~core::kFreshCell;
    before[c] = {ids_of(dt, c), c->info().bits};
  }
  return before;
}

std::vector<core::Vertex_handle> flag(core::Delaunay& dt, const std::function<bool(std::uint32_t)>& going) {
  std::vector<core::Vertex_handle> list;
  for (auto v = dt.finite_vertices_begin(); v != dt.finite_vertices_end(); ++v) {
    if (!going(v->info().id)) continue;
    v->info().flags |= kGoing;
    list.push_back(v);
  }
  return list;
}

/// Removes the points `going` names through a HoleRefill and checks the result against the
/// definition; returns whether the refill was possible.
bool remove_and_check(const std::vector<Vec3>& points, const std::function<bool(std::uint32_t)>& going) {
  core::Delaunay dt = triangulate(points, [](std::uint32_t) { return true; });
  const auto before = give_states(dt, 9);
  const std::vector<core::Vertex_handle> list = flag(dt, going);
  EXPECT_FALSE(list.empty());
  std::vector<core::Cell_handle> fillers;
  bool possible = false;
  {
    streaming::HoleRefill refill(dt, list, kGoing, kMark);
    possible = refill.possible();
    if (possible) fillers = refill.apply();
  }
  EXPECT_TRUE(dt.is_valid());
  const std::set<core::Cell_handle> made(fillers.begin(), fillers.end());
  if (!possible) {
    // Untouched: the same cells, the same states, no mark left.
    EXPECT_EQ(dt.number_of_vertices(), points.size());
    EXPECT_EQ(dt.number_of_cells(), before.size());
    for (auto c = dt.all_cells_begin(); c != dt.all_cells_end(); ++c) {
      auto it = before.find(c);
      EXPECT_TRUE(it != before.end() && it->second.first == ids_of(dt, c) && it->second.second == c->info().bits);
    }
    return false;
  }
  std::size_t gone = 0;
  for (std::uint32_t i = 0; i < points.size(); ++i) gone += going(i);
  EXPECT_EQ(dt.number_of_vertices(), points.size() - gone);
  const core::Delaunay fresh = triangulate(points, [&](std::uint32_t i) { return !going(i); });
  EXPECT_EQ(cells_of(dt), cells_of(fresh));
  for (auto c = dt.all_cells_begin(); c != dt.all_cells_end(); ++c) {
    if (made.count(c)) {
      EXPECT_EQ(c->info().bits, core::kFreshCell);
      continue;
    }
    auto it = before.find(c);
    EXPECT_TRUE(it != before.end() && it->second.first == ids_of(dt, c) && it->second.second == c->info().bits)
        << "a cell away from the hole changed";
  }
  return true;
}

TEST(HoleRefill, RemovesAClusterOfVerticesAsTheTriangulationOfTheRestWouldHaveIt) {
  const std::vector<Vec3> points = random_in_cube(1500, 4);
  auto near_center = [&](std::uint32_t i) {
    const Vec3& p = points[i];
    return p.x * p.x + p.y * p.y + p.z * p.z < 0.15;
  };
  EXPECT_TRUE(remove_and_check(points, near_center));
}

TEST(HoleRefill, RemovesScatteredVerticesWithOverlappingStars) {
  // Points of a sphere's surface with a few inside: the inner ones see the whole surface, as the
  // bounded regime's scaffolding points inside a closed object do.
  std::vector<Vec3> points = random_on_sphere(800, 6);
  const std::vector<Vec3> inner = random_in_cube(12, 8);
  for (const Vec3& p : inner) points.push_back({0.5 * p.x, 0.5 * p.y, 0.5 * p.z});
  EXPECT_TRUE(remove_and_check(points, [&](std::uint32_t i) { return i >= 800 && i % 3 != 0; }));
}

TEST(HoleRefill, RefusesAHoleThatReachesTheHull) {
  const std::vector<Vec3> points = random_in_cube(300, 2);
  std::uint32_t extreme = 0;
  for (std::uint32_t i = 0; i < points.size(); ++i)
    if (points[i].x > points[extreme].x) extreme = i;
  EXPECT_FALSE(remove_and_check(points, [&](std::uint32_t i) { return i == extreme || i % 50 == 7; }));
}

TEST(HoleRefill, RefillsAmongCosphericalPointsAsCgalTriangulatesThem) {
  // A grid: every cube of it is cospherical, so the hole's kept vertices have many Delaunay
  // triangulations. CGAL's symbolic perturbation makes the triangulation unique, for the small
  // one as for the whole, so the refill matches the boundary and the fresh triangulation.
  std::vector<Vec3> points;
  for (int x = 0; x < 7; ++x)
    for (int y = 0; y < 7; ++y)
      for (int z = 0; z < 7; ++z) points.push_back({double(x), double(y), double(z)});
  for (std::uint32_t a : {171u, 172u, 120u})
    EXPECT_TRUE(remove_and_check(points, [&](std::uint32_t i) { return i == a || i == a + 8 || i == a + 49; }));
}

}  // namespace
}  // namespace convect::test
