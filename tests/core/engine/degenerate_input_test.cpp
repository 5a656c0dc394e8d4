// Degenerate inputs (CGAL's lowdim.cpp habit): too few points, coplanar, collinear, duplicates,
// non-finite coordinates, a single tetrahedron.
#include <gtest/gtest.h>

#include <cmath>

#include "convect/core/error.hpp"
#include "convect/core/reconstruct.hpp"

namespace convect::test {
namespace {

using core::Vec3;

std::string error_of(const std::vector<Vec3>& points) {
  try {
    core::reconstruct(points, {});
  } catch (const core::InvalidInput& e) {
    return e.what();
  }
  return "";
}

TEST(DegenerateInput, EmptyInputIsRejected) {
  EXPECT_NE(error_of({}).find("fewer than 4 affinely independent points"), std::string::npos);
}

TEST(DegenerateInput, ThreePointsAreRejected) {
  EXPECT_NE(error_of({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}).find("dimension 2"), std::string::npos);
}

TEST(DegenerateInput, CoplanarPointsAreRejected) {
  std::vector<Vec3> p;
  for (int i = 0; i < 10; ++i)
    for (int j = 0; j < 10; ++j) p.push_back({double(i), double(j), 0.5 * i + 0.25 * j});
  const std::string e = error_of(p);
  EXPECT_NE(e.find("fewer than 4 affinely independent points"), std::string::npos) << e;
  EXPECT_NE(e.find("100 distinct"), std::string::npos) << e;
}

TEST(DegenerateInput, CollinearPointsAreRejected) {
  std::vector<Vec3> p;
  for (int i = 0; i < 10; ++i) p.push_back({double(i), 2.0 * i, -1.0 * i});
  EXPECT_NE(error_of(p).find("dimension 1"), std::string::npos);
}

TEST(DegenerateInput, AllDuplicatesAreRejected) {
  std::vector<Vec3> p(50, Vec3{1, 2, 3});
  EXPECT_NE(error_of(p).find("1 distinct"), std::string::npos);
}

TEST(DegenerateInput, NonFiniteCoordinateNamesThePoint) {
  std::vector<Vec3> p{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0, NAN, 0}};
  EXPECT_NE(error_of(p).find("point 4 has a non-finite coordinate"), std::string::npos);
  p[4] = {INFINITY, 0, 0};
  EXPECT_NE(error_of(p).find("point 4"), std::string::npos);
}

TEST(DegenerateInput, FatTetrahedronGivesItsFourOutwardFacets) {
  // No vertex lies inside the diametral sphere of the opposite face: nothing opens.
  const std::vector<Vec3> p{{0, 0, 0}, {1, 0, 0}, {0.5, std::sqrt(3.0) / 2, 0}, {0.5, std::sqrt(3.0) / 6, 0.9}};
  core::ReconstructionOptions o;
  o.mode = core::SurfaceMode::raw;
  const core::Reconstruction r = core::reconstruct(p, o);
  ASSERT_EQ(r.mesh.triangles.size(), 4u);
  EXPECT_EQ(r.stats.thin_facets, 0u);
  // Every facet's normal points away from the fourth vertex.
  for (const auto& t : r.mesh.triangles) {
    const Vec3 &a = r.mesh.vertices[t[0]], &b = r.mesh.vertices[t[1]], &c = r.mesh.vertices[t[2]];
    int d = 0;
    while (d == int(t[0]) || d == int(t[1]) || d == int(t[2])) ++d;
    const Vec3& q = r.mesh.vertices[d];
    const double ux = b.x - a.x, uy = b.y - a.y, uz = b.z - a.z, vx = c.x - a.x, vy = c.y - a.y, vz = c.z - a.z;
    const double nx = uy * vz - uz * vy, ny = uz * vx - ux * vz, nz = ux * vy - uy * vx;
    EXPECT_LT(nx * (q.x - a.x) + ny * (q.y - a.y) + nz * (q.z - a.z), 0);
  }
}

TEST(DegenerateInput, FlatTetrahedronIsSweptAndLeavesThinFacets) {
  // The apex is inside the diametral sphere of the base: the base opens, the cell is swept, and
  // the three side facets (openable from neither side) remain as thin facets.
  const std::vector<Vec3> p{{0, 0, 0}, {1, 0, 0}, {0.5, std::sqrt(3.0) / 2, 0}, {0.5, std::sqrt(3.0) / 6, 0.05}};
  core::ReconstructionOptions o;
  o.mode = core::SurfaceMode::raw;
  const core::Reconstruction raw = core::reconstruct(p, o);
  EXPECT_EQ(raw.stats.swept_cells, 1u);
  EXPECT_EQ(raw.stats.thin_facets, 3u);
  EXPECT_EQ(raw.mesh.triangles.size(), 3u);
  const core::Reconstruction surface = core::reconstruct(p, {});
  EXPECT_TRUE(surface.mesh.triangles.empty());
}

}  // namespace
}  // namespace convect::test
