// core::insert_points with a HoleObserver: the facets it reports bound exactly the cells whose
// circumspheres hold the new point (the hole, by the Delaunay definition), the new cell on each is
// the one across from the outside cell, and the triangulation is the one plain insertion builds.
#include <gtest/gtest.h>

#include <set>

#include "convect/core/delaunay_insertion.hpp"
#include "test_points.hpp"

namespace convect::test {
namespace {

using core::Cell_handle;
using core::Vertex_handle;

/// The cells as sorted vertex ids (the infinite vertex as -1).
std::set<std::array<std::int64_t, 4>> cells_of(const core::Delaunay& dt) {
  std::set<std::array<std::int64_t, 4>> out;
  for (auto c = dt.all_cells_begin(); c != dt.all_cells_end(); ++c) {
    std::array<std::int64_t, 4> ids;
    for (int i = 0; i < 4; ++i) ids[i] = dt.is_infinite(c->vertex(i)) ? -1 : std::int64_t(c->vertex(i)->info().id);
    std::sort(ids.begin(), ids.end());
    out.insert(ids);
  }
  return out;
}

/// Checks each hole against the definition and that each new cell sits where it is announced.
struct CheckingObserver : core::HoleObserver {
  const core::Delaunay& dt;
  core::Point next;                                // the point being inserted
  std::vector<std::pair<Cell_handle, int>> outside;  // per boundary facet: the outside cell, its facet index
  std::size_t holes = 0, facets = 0;

  explicit CheckingObserver(const core::Delaunay& t) : dt(t) {}
  /// The Delaunay conflict of a finite cell: the point strictly inside its circumsphere.
  bool in_conflict(Cell_handle c) const {
    return CGAL::side_of_bounded_sphere(c->vertex(0)->point(), c->vertex(1)->point(), c->vertex(2)->point(),
                                        c->vertex(3)->point(), next) == CGAL::ON_BOUNDED_SIDE;
  }
  void boundary_facet(Cell_handle c, int i) override {
    ++facets;
    Cell_handle n = c->neighbor(i);
    if (!dt.is_infinite(c)) {
      EXPECT_TRUE(in_conflict(c)) << "a hole cell whose circumsphere does not hold the point";
    }
    if (!dt.is_infinite(n)) {
      EXPECT_FALSE(in_conflict(n)) << "an outside cell whose circumsphere holds the point";
    }
    outside.emplace_back(n, n->index(c));
  }
  void inserted(Vertex_handle v) override {
    ++holes;
    EXPECT_EQ(v->point(), next);
    for (const auto& [n, j] : outside) EXPECT_TRUE(n->neighbor(j)->has_vertex(v));
    // The new cells are the boundary facets joined to v, one each.
    std::vector<Cell_handle> star;
    dt.incident_cells(v, std::back_inserter(star));
    EXPECT_EQ(star.size(), outside.size());
    outside.clear();
  }
};

TEST(HoleObserver, HolesAreTheConflictRegionsAndTheResultIsPlainInsertion) {
  const std::vector<Vec3> first = random_in_cube(300, 31), second = random_in_cube(400, 32);
  core::Delaunay plain, observed;
  core::insert_points(plain, first, nullptr, 0, nullptr, {});
  core::insert_points(plain, second, nullptr, 300, nullptr, {});
  core::insert_points(observed, first, nullptr, 0, nullptr, {});
  // One point at a time, so the observer knows which.
  CheckingObserver check(observed);
  for (std::size_t i = 0; i < second.size(); ++i) {
    check.next = core::Point(second[i].x, second[i].y, second[i].z);
    const std::vector<std::uint32_t> id{static_cast<std::uint32_t>(300 + i)};
    core::insert_points(observed, {second[i]}, &id, 0, nullptr, {}, &check);
  }
  EXPECT_EQ(check.holes, second.size());
  EXPECT_GT(check.facets, 4 * second.size());
  EXPECT_TRUE(observed.is_valid());
  EXPECT_TRUE(cells_of(observed) == cells_of(plain));
}

}  // namespace
}  // namespace convect::test
