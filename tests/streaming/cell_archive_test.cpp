// CellArchive against the definition of a rebuild on a subset: the new triangulation is a valid
// Delaunay triangulation of the kept points with their data; every old cell made of kept vertices
// alone is still a cell (a Delaunay cell stays Delaunay in a subset) and gets its state back,
// each facet bit with the vertex it is opposite to; every other cell gets the filler's state;
// tickets lead to the cell with the same vertices.
#include <gtest/gtest.h>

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

TEST(CellArchive, RebuildKeepsTheCellsOfKeptVerticesWithTheirState) {
  const std::vector<Vec3> points = random_in_cube(600, 11);
  core::Delaunay dt;
  for (std::uint32_t i = 0; i < points.size(); ++i) {
    core::Vertex_handle v = dt.insert(core::Point(points[i].x, points[i].y, points[i].z));
    v->info().id = i;
    v->info().slice = 7 + i;
  }
  std::mt19937 rng(5);
  std::uniform_int_distribution<int> bits(0, 0xffff);
  auto kept = [](core::Vertex_handle v) { return v->point().x() > -0.3; };
  std::map<std::set<std::uint32_t>, State> expected;
  std::vector<std::set<std::uint32_t>> named_ids;
  for (auto c = dt.all_cells_begin(); c != dt.all_cells_end(); ++c) {
    c->info().bits = std::uint16_t(bits(rng));
    bool all_kept = true;
    for (int i = 0; i < 4; ++i) all_kept = all_kept && (dt.is_infinite(c->vertex(i)) || kept(c->vertex(i)));
    if (all_kept) expected[ids_of(dt, c)] = state_of(dt, c, c->info().bits);
  }
  std::size_t kept_vertices = 0;
  for (auto v = dt.finite_vertices_begin(); v != dt.finite_vertices_end(); ++v) kept_vertices += kept(v);
  ASSERT_GT(expected.size(), 500u);

  streaming::CellArchive archive(dt, kept, kFiller);
  EXPECT_TRUE(archive.spans_three_dimensions());
  std::vector<std::uint32_t> tickets;
  std::size_t n = 0;
  for (auto c = dt.all_cells_begin(); c != dt.all_cells_end(); ++c) {
    if (!expected.count(ids_of(dt, c)) || c->info().bits == kFiller || n++ % 7 != 0) continue;
    tickets.push_back(archive.name(c));
    named_ids.push_back(ids_of(dt, c));
    EXPECT_EQ(archive.name(c), tickets.back());  // the same cell, the same ticket
  }
  archive.rebuild(dt);

  ASSERT_TRUE(dt.is_valid());
  ASSERT_EQ(dt.number_of_vertices(), kept_vertices);
  for (auto v = dt.finite_vertices_begin(); v != dt.finite_vertices_end(); ++v) {
    const Vec3& p = points[v->info().id];
    EXPECT_EQ(v->point(), core::Point(p.x, p.y, p.z));
    EXPECT_EQ(v->info().slice, 7 + v->info().id);
    EXPECT_TRUE(archive.vertex(archive.number(v)) == core::Vertex_handle(v));
  }
  std::size_t found = 0, fillers = 0;
  for (auto c = dt.all_cells_begin(); c != dt.all_cells_end(); ++c) {
    const std::uint16_t adopted = archive.adopt(c);
    auto e = expected.find(ids_of(dt, c));
    if (e == expected.end()) {
      EXPECT_EQ(adopted, kFiller);
      ++fillers;
      continue;
    }
    ++found;
    const State got = state_of(dt, c, adopted);
    EXPECT_EQ(got.other, e->second.other);
    EXPECT_EQ(got.facet_bits, e->second.facet_bits);
  }
  EXPECT_EQ(found, expected.size());  // none lost
  EXPECT_GT(fillers, 0u);
  ASSERT_FALSE(tickets.empty());
  for (std::size_t t = 0; t < tickets.size(); ++t) EXPECT_EQ(ids_of(dt, archive.named(tickets[t])), named_ids[t]);
}

TEST(CellArchive, KnowsWhenTheKeptVerticesAreFlat) {
  core::Delaunay dt;
  for (const Vec3& p : random_in_cube(50, 2)) dt.insert(core::Point(p.x, p.y, 0));
  for (const Vec3& p : random_in_cube(5, 3)) dt.insert(core::Point(p.x, p.y, 0.5 + 0.4 * p.z));
  ASSERT_EQ(dt.dimension(), 3);
  EXPECT_FALSE(streaming::CellArchive(dt, [](core::Vertex_handle v) { return v->point().z() == 0; }, kFiller)
                   .spans_three_dimensions());
  EXPECT_TRUE(streaming::CellArchive(dt, [](core::Vertex_handle) { return true; }, kFiller).spans_three_dimensions());
}

}  // namespace
}  // namespace convect::test
