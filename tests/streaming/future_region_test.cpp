// FutureRegion's certificates against the definition: a cell called final has no point of the
// future region inside or on its circumsphere (checked with CGAL's exact side_of_sphere on the
// region's points nearest the sphere's center and on random points of it).
#include <gtest/gtest.h>

#include <random>

#include "../core/engine/test_points.hpp"
#include "future_region.hpp"

namespace convect::test {
namespace {

TEST(FutureRegion, FinalCellsCannotBeReachedByLaterPoints) {
  const streaming::Box box{{-1, -1, -1}, {1, 1, 1}};
  core::Delaunay dt;
  for (const Vec3& p : random_in_cube(400, 5)) dt.insert(core::Point(p.x, p.y, p.z));
  std::mt19937 rng(3);
  int finals = 0, checked = 0;
  for (double bound : {-0.5, 0.0, 0.6}) {
    streaming::FutureRegion future(box, streaming::Axis::z);
    future.raise(bound);
    std::uniform_real_distribution<double> u(-1, 1), w(bound, 1);
    for (auto c = dt.finite_cells_begin(); c != dt.finite_cells_end(); ++c) {
      ++checked;
      if (!future.cell_is_final(dt, c)) continue;
      ++finals;
      const core::Point center = CGAL::circumcenter(c->vertex(0)->point(), c->vertex(1)->point(),
                                                    c->vertex(2)->point(), c->vertex(3)->point());
      const core::Point nearest(std::clamp(center.x(), -1.0, 1.0), std::clamp(center.y(), -1.0, 1.0),
                                std::clamp(center.z(), bound, 1.0));
      auto outside = [&](const core::Point& q) {
        return CGAL::side_of_bounded_sphere(c->vertex(0)->point(), c->vertex(1)->point(), c->vertex(2)->point(),
                                            c->vertex(3)->point(), q) == CGAL::ON_UNBOUNDED_SIDE;
      };
      ASSERT_TRUE(outside(nearest));
      for (int s = 0; s < 20; ++s) ASSERT_TRUE(outside(core::Point(u(rng), u(rng), w(rng))));
    }
  }
  EXPECT_GT(finals, 100);
  EXPECT_LT(finals, checked);
}

TEST(FutureRegion, HullCellIsFinalOnlyWhenTheRegionIsInside) {
  // A small tetrahedron near the bottom of the box: the region z >= -8.5 lies beyond each of
  // its hull facets but the bottom one (z = -9), whose outer side no later point can reach.
  const streaming::Box box{{-10, -10, -10}, {10, 10, 10}};
  core::Delaunay dt;
  for (const core::Point& p : {core::Point(0, 0, -9), core::Point(1, 0, -9), core::Point(0, 1, -9), core::Point(0, 0, -8)})
    dt.insert(p);
  streaming::FutureRegion future(box, streaming::Axis::z);
  future.raise(-8.5);
  int finals = 0;
  for (auto c = dt.all_cells_begin(); c != dt.all_cells_end(); ++c)
    if (dt.is_infinite(c)) finals += future.cell_is_final(dt, c);
  EXPECT_EQ(finals, 1);
  future.close();
  for (auto c = dt.all_cells_begin(); c != dt.all_cells_end(); ++c) EXPECT_TRUE(future.cell_is_final(dt, c));
}

TEST(FutureRegion, FartherThanKeepsAMarginForRounding) {
  const streaming::Box box{{0, 0, 0}, {1, 1, 1}};
  streaming::FutureRegion future(box, streaming::Axis::x);
  future.raise(0.5);
  EXPECT_TRUE(future.farther_than(core::Point(0, 0.5, 0.5), 0.2499));
  EXPECT_FALSE(future.farther_than(core::Point(0, 0.5, 0.5), 0.25));
  EXPECT_FALSE(future.farther_than(core::Point(0.7, 0.5, 0.5), 1e-30));
}

}  // namespace
}  // namespace convect::test
