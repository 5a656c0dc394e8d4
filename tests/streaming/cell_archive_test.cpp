// CellArchive against the definition of a rebuild on a subset, both ways (copied, triangulated
// again): the new triangulation is valid, has the cells CGAL's Delaunay triangulation of the kept
// points has, and their data; every old cell made of kept vertices alone is still a cell (a
// Delaunay cell stays Delaunay in a subset) and gets its state back, each facet bit with the
// vertex it is opposite to; every other cell gets the filler's state; tickets lead to the cell
// with the same vertices; a copied rebuild makes its cells in the old ones' slots; the heap's
// stages read as the rebuild goes.
#include <gtest/gtest.h>

#include <functional>
#include <map>
#include <random>
#include <set>

#include "../core/engine/test_points.hpp"
#include "cell_archive.hpp"

namespace convect::test {
namespace {

constexpr std::uint32_t kInfinite = std::numeric_limits<std::uint32_t>::max() - 1;
constexpr std::uint16_t kFiller = 0x0600;

std::uint32_t id_of(const core::Delaunay& dt, core::Vertex_handle v) { return dt.is_infinite(v) ? kInfinite : v->info().id; }

std::set<std::uint32_t> ids_of(const core::Delaunay& dt, core::Cell_handle c) {
  std::set<std::uint32_t> ids;
  for (int i = 0; i < 4; ++i) ids.insert(id_of(dt, c->vertex(i)));
  return ids;
}

/// A cell's state as facet bits by the id of the opposite vertex, and the other bits.
struct State {
  std::map<std::uint32_t, int> facet_bits;  // id -> (bit i) | (bit 4 + i) << 1
  std::uint16_t other = 0;
};

State state_of(const core::Delaunay& dt, core::Cell_handle c, std::uint16_t bits) {
  State s;
  for (int i = 0; i < 4; ++i) s.facet_bits[id_of(dt, c->vertex(i))] = ((bits >> i) & 1) | (((bits >> (4 + i)) & 1) << 1);
  s.other = bits & ~std::uint16_t(0xff);
  return s;
}

constexpr std::uint8_t kGoing = 32;
constexpr std::uint16_t kMark = 1u << 11;

/// Flags the vertices not kept and lists them.
std::vector<core::Vertex_handle> going(core::Delaunay& dt, const std::function<bool(core::Vertex_handle)>& kept) {
  std::vector<core::Vertex_handle> list;
  for (auto v = dt.finite_vertices_begin(); v != dt.finite_vertices_end(); ++v) {
    if (kept(v)) continue;
    v->info().flags |= kGoing;
    list.push_back(v);
  }
  return list;
}

/// Rebuilds a random triangulation of `points` without the vertices not `kept`, with random cell
/// states, and checks it against the definition; `copied`: the way the rebuild must take.
void rebuild_and_check(const std::vector<Vec3>& points, const std::function<bool(core::Vertex_handle)>& kept,
                       bool copied) {
  core::Delaunay dt;
  for (std::uint32_t i = 0; i < points.size(); ++i) {
    core::Vertex_handle v = dt.insert(core::Point(points[i].x, points[i].y, points[i].z));
    v->info().id = i;
    v->info().slice = 7 + i;
  }
  std::mt19937 rng(5);
  std::uniform_int_distribution<int> bits(0, 0xffff);
  std::map<std::set<std::uint32_t>, State> expected;
  std::vector<std::set<std::uint32_t>> named_ids;
  for (auto c = dt.all_cells_begin(); c != dt.all_cells_end(); ++c) {
    c->info().bits = std::uint16_t(bits(rng)) & ~kMark & ~core::kFreshCell;  // the engine has seen every cell
    bool all_kept = true;
    for (int i = 0; i < 4; ++i) all_kept = all_kept && (dt.is_infinite(c->vertex(i)) || kept(c->vertex(i)));
    if (all_kept) expected[ids_of(dt, c)] = state_of(dt, c, c->info().bits);
  }
  std::vector<core::Point> kept_points;
  for (auto v = dt.finite_vertices_begin(); v != dt.finite_vertices_end(); ++v)
    if (kept(v)) kept_points.push_back(v->point());
  ASSERT_GT(expected.size(), 500u);

  const std::vector<core::Vertex_handle> leaving = going(dt, kept);
  EXPECT_TRUE(streaming::CellArchive::spans_three_dimensions(dt, kGoing));
  streaming::StreamStats::RebuildHeap heap;
  streaming::CellArchive archive(dt, leaving, kGoing, kMark, kFiller, &heap);
  EXPECT_EQ(archive.copies(), copied);
  std::vector<std::uint32_t> tickets;
  std::size_t n = 0;
  for (auto c = dt.all_cells_begin(); c != dt.all_cells_end(); ++c) {
    if (!expected.count(ids_of(dt, c)) || c->info().bits == kFiller || n++ % 7 != 0) continue;
    tickets.push_back(archive.name(c));
    named_ids.push_back(ids_of(dt, c));
    EXPECT_EQ(archive.name(c), tickets.back());  // the same cell, the same ticket
  }
  for (auto c = dt.all_cells_begin(); c != dt.all_cells_end(); ++c)
    EXPECT_EQ(c->info().bits & kMark, 0) << "the refill's mark is left on a cell";
  std::set<const core::Tds::Cell*> old_slots;
  for (auto c = dt.all_cells_begin(); c != dt.all_cells_end(); ++c) old_slots.insert(&*c);
  const std::size_t old_capacity = dt.tds().cells().capacity();
  archive.rebuild(dt);
  if (copied) {
    // The new cells take the old ones' slots, but for a few in the refill plan's own first
    // blocks (made before its triangulation reached three dimensions and took the room): no new
    // block beyond those.
    EXPECT_GT(heap.planned, 0u);
    std::size_t outside = 0, count = 0;
    for (auto c = dt.all_cells_begin(); c != dt.all_cells_end(); ++c, ++count) outside += !old_slots.count(&*c);
    EXPECT_LE(outside, count / 100);
    EXPECT_LE(dt.tds().cells().capacity(), old_capacity + count / 100);
  } else {
    // The heap's stages: the old cells go before the new ones come, the archive beside both.
    EXPECT_LT(heap.cleared, heap.archived);
    EXPECT_GT(heap.rebuilt, heap.cleared);
  }

  ASSERT_TRUE(dt.is_valid());
  ASSERT_EQ(dt.number_of_vertices(), kept_points.size());
  for (auto v = dt.finite_vertices_begin(); v != dt.finite_vertices_end(); ++v) {
    const Vec3& p = points[v->info().id];
    EXPECT_EQ(v->point(), core::Point(p.x, p.y, p.z));
    EXPECT_EQ(v->info().slice, 7 + v->info().id);
    EXPECT_TRUE(archive.vertex(archive.number(v)) == core::Vertex_handle(v));
  }
  // The cells are the Delaunay triangulation of the kept points, as CGAL builds it afresh.
  core::Delaunay fresh(kept_points.begin(), kept_points.end());
  std::set<std::set<core::Point>> fresh_cells, cells;
  auto corners = [](const core::Delaunay& t, core::Cell_handle c) {
    std::set<core::Point> s;
    for (int i = 0; i < 4; ++i) s.insert(t.is_infinite(c->vertex(i)) ? core::Point(1e9, 1e9, 1e9) : c->vertex(i)->point());
    return s;
  };
  for (auto c = fresh.all_cells_begin(); c != fresh.all_cells_end(); ++c) fresh_cells.insert(corners(fresh, c));
  for (auto c = dt.all_cells_begin(); c != dt.all_cells_end(); ++c) cells.insert(corners(dt, c));
  EXPECT_EQ(cells, fresh_cells);
  std::size_t found = 0, fillers = 0;
  for (auto c = dt.all_cells_begin(); c != dt.all_cells_end(); ++c) {
    auto e = expected.find(ids_of(dt, c));
    if (e == expected.end()) {
      EXPECT_EQ(c->info().bits, kFiller);
      ++fillers;
      continue;
    }
    ++found;
    const State got = state_of(dt, c, c->info().bits);
    EXPECT_EQ(got.other, e->second.other);
    EXPECT_EQ(got.facet_bits, e->second.facet_bits);
  }
  EXPECT_EQ(found, expected.size());  // none lost
  EXPECT_GT(fillers, 0u);
  ASSERT_FALSE(tickets.empty());
  for (std::size_t t = 0; t < tickets.size(); ++t) EXPECT_EQ(ids_of(dt, archive.named(tickets[t])), named_ids[t]);
}

TEST(CellArchive, CopiesTheCellsThatStayWhenTheHoleIsInside) {
  rebuild_and_check(random_in_cube(600, 11), [](core::Vertex_handle v) { return CGAL::squared_distance(v->point(), core::Point(0, 0, 0)) > 0.3; },
                    true);
}

TEST(CellArchive, CopiesWhenAFewGoingVerticesAreOnTheHull) {
  // As in the bounded regime: the hull is a box's corners (kept) and points on its faces, some of
  // them going, with points inside it; those leave first, one by one.
  std::vector<Vec3> points = random_in_cube(600, 11);
  for (int k = 0; k < 8; ++k) points.push_back({k & 1 ? 2.0 : -2.0, k & 2 ? 2.0 : -2.0, k & 4 ? 2.0 : -2.0});
  for (const Vec3& p : random_in_cube(40, 12)) {
    points.push_back({2.0, 2 * p.y, 2 * p.z});
    points.push_back({2 * p.x, -2.0, 2 * p.z});
  }
  rebuild_and_check(points,
                    [](core::Vertex_handle v) {
                      const core::Point& p = v->point();
                      const bool corner = std::abs(p.x()) == 2 && std::abs(p.y()) == 2 && std::abs(p.z()) == 2;
                      return corner || (p.x() > -0.3 && p.y() > -1.5);
                    },
                    true);
}

TEST(CellArchive, TriangulatesAgainWhenManyGoingVerticesAreOnTheHull) {
  // Points on a sphere are all on the hull: about 200 go, more than kHullRemovals (and points
  // inside a cube come to the hull behind those removed).
  rebuild_and_check(random_on_sphere(600, 11), [](core::Vertex_handle v) { return v->point().x() > -0.3; }, false);
  rebuild_and_check(random_in_cube(600, 11), [](core::Vertex_handle v) { return v->point().x() > -0.3; }, false);
}

TEST(CellArchive, CopiesAmongCosphericalPoints) {
  // A grid: every cube's eight corners on one sphere; CGAL's symbolic perturbation decides.
  std::vector<Vec3> grid;
  for (int i = 0; i < 9; ++i)
    for (int j = 0; j < 9; ++j)
      for (int k = 0; k < 9; ++k) grid.push_back({i / 4.0 - 1, j / 4.0 - 1, k / 4.0 - 1});
  rebuild_and_check(grid, [](core::Vertex_handle v) { return std::abs(v->point().x()) > 0.3 || std::abs(v->point().y()) > 0.6 || std::abs(v->point().z()) > 0.6;
                    },
                    true);
}

TEST(CellArchive, TriangulatesAgainWhenTheRefillFailsOnceTheOldCellsAreGone) {
  // The refill's plan runs after the old cells are freed. It cannot fail on a Delaunay
  // triangulation; to reach that path, a kept vertex on the hole's boundary is moved to the
  // hole's middle between the archive and the rebuild, so that the hole's boundary is no longer
  // made of facets of its vertices' triangulation. The rebuild then triangulates the kept vertices
  // again and gives each cell whose vertices an archived cell had that cell's state, and the
  // tickets still lead to them.
  core::Delaunay dt;
  const std::vector<Vec3> points = random_in_cube(600, 11);
  for (std::uint32_t i = 0; i < points.size(); ++i) dt.insert(core::Point(points[i].x, points[i].y, points[i].z))->info().id = i;
  auto kept = [](core::Vertex_handle v) { return CGAL::squared_distance(v->point(), core::Point(0, 0, 0)) > 0.3; };
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> bits(0, 0xffff);
  std::map<std::set<std::uint32_t>, std::uint16_t> state;  // facet bits aside (they follow vertices)
  for (auto c = dt.all_cells_begin(); c != dt.all_cells_end(); ++c) {
    c->info().bits = std::uint16_t(bits(rng)) & ~kMark & ~core::kFreshCell;
    state[ids_of(dt, c)] = c->info().bits & ~std::uint16_t(0xff);
  }
  core::Vertex_handle nearest;
  for (auto v = dt.finite_vertices_begin(); v != dt.finite_vertices_end(); ++v)
    if (kept(v) && (nearest == core::Vertex_handle() ||
                    CGAL::squared_distance(v->point(), core::Point(0, 0, 0)) <
                        CGAL::squared_distance(nearest->point(), core::Point(0, 0, 0))))
      nearest = v;
  const std::vector<core::Vertex_handle> leaving = going(dt, kept);
  streaming::CellArchive archive(dt, leaving, kGoing, kMark, kFiller);
  ASSERT_TRUE(archive.copies());
  std::vector<std::uint32_t> tickets;
  std::vector<std::set<std::uint32_t>> named_ids;
  for (auto c = dt.all_cells_begin(); c != dt.all_cells_end(); ++c) {
    bool all_kept = true;
    for (int i = 0; i < 4; ++i) all_kept = all_kept && (dt.is_infinite(c->vertex(i)) || kept(c->vertex(i)));
    if (!all_kept) continue;
    tickets.push_back(archive.name(c));
    named_ids.push_back(ids_of(dt, c));
  }
  nearest->set_point(core::Point(0, 0, 0));
  archive.rebuild(dt);
  EXPECT_FALSE(archive.copies());
  ASSERT_TRUE(dt.is_valid());
  std::size_t found = 0;
  for (std::size_t t = 0; t < tickets.size(); ++t) {
    const core::Cell_handle c = archive.named(tickets[t]);
    if (c == core::Cell_handle()) continue;  // destroyed by the moved vertex
    ++found;
    EXPECT_EQ(ids_of(dt, c), named_ids[t]);
    EXPECT_EQ(c->info().bits & ~std::uint16_t(0xff), state[named_ids[t]]);
  }
  EXPECT_GT(found, tickets.size() / 2);
}

TEST(CellArchive, KnowsWhenTheKeptVerticesAreFlat) {
  core::Delaunay dt;
  for (const Vec3& p : random_in_cube(50, 2)) dt.insert(core::Point(p.x, p.y, 0));
  for (const Vec3& p : random_in_cube(5, 3)) dt.insert(core::Point(p.x, p.y, 0.5 + 0.4 * p.z));
  ASSERT_EQ(dt.dimension(), 3);
  EXPECT_TRUE(streaming::CellArchive::spans_three_dimensions(dt, kGoing));
  going(dt, [](core::Vertex_handle v) { return v->point().z() == 0; });
  EXPECT_FALSE(streaming::CellArchive::spans_three_dimensions(dt, kGoing));
}

}  // namespace
}  // namespace convect::test
