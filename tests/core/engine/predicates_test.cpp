// in_diametral_sphere against CGAL's exact side_of_bounded_sphere, on generic, degenerate
// (exactly on the sphere), near-degenerate and badly scaled inputs.
#include <gtest/gtest.h>

#include <random>

#include "convect/core/predicates.hpp"
#include "test_points.hpp"

namespace convect::test {
namespace {

using core::Point;

bool exact(const Point& a, const Point& b, const Point& c, const Point& d) {
  return CGAL::side_of_bounded_sphere(a, b, c, d) == CGAL::ON_BOUNDED_SIDE;
}

Point at(const Vec3& v, double scale = 1, double offset = 0) {
  return Point(v.x * scale + offset, v.y * scale + offset, v.z * scale + offset);
}

void expect_agrees_on(const std::vector<Vec3>& pts, unsigned seed, int trials, double scale, double offset) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<std::size_t> pick(0, pts.size() - 1);
  int inside = 0;
  for (int t = 0; t < trials; ++t) {
    const Point a = at(pts[pick(rng)], scale, offset), b = at(pts[pick(rng)], scale, offset),
                c = at(pts[pick(rng)], scale, offset), d = at(pts[pick(rng)], scale, offset);
    if (CGAL::collinear(a, b, c)) continue;
    const bool expected = exact(a, b, c, d);
    inside += expected;
    ASSERT_EQ(core::in_diametral_sphere(a, b, c, d), expected) << "trial " << t;
  }
  EXPECT_GT(inside, 0);
}

TEST(DiametralSphere, AgreesWithExactPredicateOnRandomPoints) {
  expect_agrees_on(random_in_cube(200, 1), 1, 20000, 1, 0);
}

TEST(DiametralSphere, AgreesOnCosphericalPointsWhereManyLieOnTheSphere) {
  // Integer points of one sphere: four of them are often exactly cospherical with the diametral
  // sphere of three others (a zero determinant that the filter must hand to the exact test).
  expect_agrees_on(integer_sphere(50), 2, 20000, 1, 0);
  expect_agrees_on(grid(4), 3, 20000, 1, 0);
}

TEST(DiametralSphere, AgreesFarFromTheOriginAndAtExtremeScales) {
  expect_agrees_on(random_in_cube(200, 4), 4, 5000, 1e-3, 1e6);
  expect_agrees_on(grid(4), 5, 5000, 0.1, 12345.678);
  expect_agrees_on(random_in_cube(200, 6), 6, 5000, 1e-90, 0);
  expect_agrees_on(random_in_cube(200, 7), 7, 5000, 1e90, 0);
}

TEST(DiametralSphere, PointOnTheSphereIsNotStrictlyInside) {
  // d is the apex of the diametral sphere of a right isosceles triangle.
  const Point a(-1, 0, 0), b(1, 0, 0), c(0, 1, 0);
  EXPECT_FALSE(core::in_diametral_sphere(a, b, c, Point(0, 0, 1)));
  EXPECT_TRUE(core::in_diametral_sphere(a, b, c, Point(0, 0, 0.999999999999)));
  EXPECT_FALSE(core::in_diametral_sphere(a, b, c, Point(0, 0, 1.000000000001)));
}

}  // namespace
}  // namespace convect::test
