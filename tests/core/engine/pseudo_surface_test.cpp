// The operations of paper 000 section 3.4 on the implicit pseudo-surface: opening a half-facet
// keeps the Euler characteristic; each of the eight collapse cases changes it as the paper's
// vertex/edge bookkeeping says (3.4.1: -2 ... 3.4.8: -2); adjacency stays symmetric throughout.
#include <gtest/gtest.h>

#include <map>

#include "convect/core/pseudo_surface.hpp"
#include "test_points.hpp"

namespace convect::test {
namespace {

using core::CollapseKind;

/// Delta chi = dV - dE + dF for each case, from the counts in sections 3.4.1 to 3.4.8.
const std::map<CollapseKind, long> kExpectedEulerChange = {
    {{0, 0}, -2}, {{1, 0}, 0}, {{2, 0}, +2}, {{3, 0}, +4},
    {{2, 1}, 0},  {{3, 1}, +2}, {{3, 2}, 0}, {{3, 3}, -2},
};

class CheckingObserver : public core::ConvectionObserver {
 public:
  explicit CheckingObserver(const core::Convection& c) : surface_(c) {}

  void before_open(const core::HalfFacet&) override { chi_before_ = surface_.euler_characteristic(); }
  void after_open(const core::HalfFacet&) override {
    ++opens;
    EXPECT_EQ(surface_.euler_characteristic(), chi_before_) << "opening a half-facet changed the topology";
  }
  void before_collapse(const core::HalfFacet& h) override {
    ASSERT_TRUE(surface_.contains(h));
    ASSERT_TRUE(surface_.contains(core::PseudoSurface::coupled(h)));
    kind_ = surface_.classify_collapse(h);
    chi_before_ = surface_.euler_characteristic();
  }
  void after_collapse(const core::HalfFacet& h) override {
    EXPECT_FALSE(surface_.contains(h));
    ++cases[kind_];
    auto expected = kExpectedEulerChange.find(kind_);
    ASSERT_NE(expected, kExpectedEulerChange.end())
        << "impossible collapse case " << kind_.common_vertices << "v" << kind_.common_edges << "e";
    EXPECT_EQ(surface_.euler_characteristic() - chi_before_, expected->second)
        << "case " << kind_.common_vertices << "v" << kind_.common_edges << "e";
  }

  int opens = 0;
  std::map<CollapseKind, int> cases;

 private:
  core::PseudoSurface surface_;
  long chi_before_ = 0;
  CollapseKind kind_{0, 0};
};

std::map<CollapseKind, int> run_checked(const std::vector<Vec3>& points, double pocket_ratio) {
  core::Delaunay dt;
  for (const Vec3& p : points) dt.insert(core::Point(p.x, p.y, p.z));
  core::Convection convection(dt, {pocket_ratio, 4});
  core::PseudoSurface surface(convection);
  EXPECT_EQ(surface.euler_characteristic(), 2) << "the convex hull is a sphere";
  CheckingObserver observer(convection);
  convection.shrink(&observer);
  EXPECT_GT(observer.opens, 0);
  return observer.cases;
}

TEST(PseudoSurface, ConvexHullIsASphere) {
  core::Delaunay dt;
  for (const Vec3& p : random_in_cube(100, 1)) dt.insert(core::Point(p.x, p.y, p.z));
  core::Convection convection(dt, {});
  EXPECT_EQ(core::PseudoSurface(convection).euler_characteristic(), 2);
  std::size_t hull_facets = 0;
  for (auto c = dt.all_cells_begin(); c != dt.all_cells_end(); ++c) hull_facets += dt.is_infinite(c);
  EXPECT_EQ(core::PseudoSurface(convection).half_facets().size(), hull_facets);
}

TEST(PseudoSurface, EveryOperationKeepsTheTopologyBookkeeping) {
  std::map<CollapseKind, int> seen;
  auto add = [&](const std::map<CollapseKind, int>& cases) {
    for (const auto& [k, n] : cases) seen[k] += n;
  };
  add(run_checked(random_on_torus(250, 1, 1.0, 0.4, 0.01), 0));
  add(run_checked(random_on_torus(250, 2, 1.0, 0.4, 0.01), 2.0));
  add(run_checked(random_patch(200, 1, 0.02), 1.5));
  add(run_checked(random_in_cube(200, 1), 1.2));
  add(run_checked(cube_surface_grid(4), 0.5));
  for (const auto& [kind, expected] : kExpectedEulerChange) {
    (void)expected;
    EXPECT_GT(seen[kind], 0) << "collapse case " << kind.common_vertices << " common vertices, " << kind.common_edges
                             << " common edges was never exercised";
  }
}

}  // namespace
}  // namespace convect::test
