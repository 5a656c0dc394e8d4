// The refinement points of the bounded regime (scaffolding.hpp) against their definitions, on
// every cell of a random triangulation: each lies strictly inside the cell's circumsphere (so
// that inserting it destroys the cell), inside the box, and where its rule puts it.
#include <gtest/gtest.h>

#include <cmath>

#include "../core/engine/test_points.hpp"
#include "scaffolding.hpp"

namespace convect::test {
namespace {

using streaming::Axis;
using streaming::coordinate;

bool strictly_inside_circumsphere(core::Cell_handle t, const core::Point& p) {
  return CGAL::side_of_bounded_sphere(t->vertex(0)->point(), t->vertex(1)->point(), t->vertex(2)->point(),
                                      t->vertex(3)->point(), p) == CGAL::ON_BOUNDED_SIDE;
}

TEST(Scaffolding, ThePolePointMovesTheCircumcenterTowardTheBoundInsideTheSphere) {
  core::Delaunay dt;
  for (const Vec3& p : random_in_cube(300, 5)) dt.insert(core::Point(p.x, p.y, p.z));
  const streaming::Box box{{-4, -4, -4}, {4, 4, 4}};
  for (Axis axis : {Axis::x, Axis::y, Axis::z}) {
    std::size_t found = 0, none = 0;
    for (auto t = dt.finite_cells_begin(); t != dt.finite_cells_end(); ++t) {
      const core::Point c = CGAL::circumcenter(t->vertex(0)->point(), t->vertex(1)->point(), t->vertex(2)->point(),
                                               t->vertex(3)->point());
      const double below = 0.25;
      const std::optional<core::Point> q = streaming::pole_refinement_point(t, below, axis, box);
      if (coordinate(c, axis) >= below || std::abs(c.x()) > 4 || std::abs(c.y()) > 4 || std::abs(c.z()) > 4) {
        if (coordinate(c, axis) >= below) {
          EXPECT_FALSE(q);
        }
        none += !q;
        continue;
      }
      if (!q) continue;  // left the box
      ++found;
      EXPECT_TRUE(strictly_inside_circumsphere(t, *q));
      EXPECT_GT(coordinate(*q, axis), coordinate(c, axis));
      EXPECT_LE(coordinate(*q, axis), below);
      for (Axis other : {Axis::x, Axis::y, Axis::z}) {
        if (other != axis) {
          EXPECT_EQ(coordinate(*q, other), coordinate(c, other));
        }
      }
    }
    EXPECT_GT(found, 300u);
    EXPECT_GT(none, 100u);
  }
}

TEST(Scaffolding, TheInnerPointLiesOnTheCellsSideOfTheEnteredFacet) {
  core::Delaunay dt;
  for (const Vec3& p : random_in_cube(300, 6)) dt.insert(core::Point(p.x, p.y, p.z));
  const streaming::Box box{{-4, -4, -4}, {4, 4, 4}};
  std::size_t found = 0;
  for (auto t = dt.finite_cells_begin(); t != dt.finite_cells_end(); ++t)
    for (int i = 0; i < 4; ++i) {
      const std::optional<core::Point> q = streaming::inner_refinement_point(t, i, box);
      if (!q) continue;
      ++found;
      EXPECT_TRUE(strictly_inside_circumsphere(t, *q));
      const core::Point &a = t->vertex((i + 1) & 3)->point(), &b = t->vertex((i + 2) & 3)->point(),
                        &c = t->vertex((i + 3) & 3)->point();
      EXPECT_EQ(CGAL::orientation(a, b, c, *q), CGAL::orientation(a, b, c, t->vertex(i)->point()));
    }
  EXPECT_GT(found, 1000u);
}

}  // namespace
}  // namespace convect::test
