// tunnel_plugs on surfaces whose tunnels are known: the triangular hole of a coarse torus is one,
// the equator of a bipyramid (which separates it) and a fat torus's hole are not.
#include <gtest/gtest.h>

#include "convect/core/tunnel_plugs.hpp"
#include "core/mesh/test_meshes.hpp"

namespace convect::core {
namespace {

std::vector<IdTriangle> ids(const Mesh& m) { return {m.triangles.begin(), m.triangles.end()}; }

std::vector<std::uint32_t> plugs_of(const std::vector<IdTriangle>& thin, const std::vector<bool>& kept,
                                    const std::vector<IdTriangle>& surface) {
  return tunnel_plugs(thin, kept, surface, surface_on_edges(thin, surface));
}

TEST(TunnelPlugs, TheHoleOfACoarseTorusIsPlugged) {
  const auto [torus, hole] = torus_with_a_triangular_hole(6);
  EXPECT_EQ(plugs_of({hole}, {false}, ids(torus)), std::vector<std::uint32_t>{0});
}

TEST(TunnelPlugs, AKeptThinFacetIsNoPlug) {
  const auto [torus, hole] = torus_with_a_triangular_hole(6);
  EXPECT_TRUE(plugs_of({hole}, {true}, ids(torus)).empty());
}

TEST(TunnelPlugs, AKeptSheetOnAMouthsEdgeCounts) {
  // A kept thin facet on the rim edge (hole[0], hole[1]) makes three other triangles there.
  const auto [torus, hole] = torus_with_a_triangular_hole(6);
  const IdTriangle fin{hole[0], hole[1], 100};
  EXPECT_TRUE(plugs_of({hole, fin}, {false, true}, ids(torus)).empty());
}

TEST(TunnelPlugs, OneTunnelTakesOnePlug) {
  // The rings j = 2 and j = 3 of grid_torus(3, 6) are both triangles across the hole: either
  // alone closes it, both would cut the band between them off as a shell. The first in the order
  // of sorted ids, ring 2's, is taken.
  const auto [torus, hole] = torus_with_a_triangular_hole(6);
  const IdTriangle ring2{2, 8, 14};
  EXPECT_EQ(plugs_of({hole, ring2}, {false, false}, ids(torus)), std::vector<std::uint32_t>{1});
  EXPECT_EQ(plugs_of({ring2, hole}, {false, false}, ids(torus)), std::vector<std::uint32_t>{0});
}

TEST(TunnelPlugs, AMouthThatSeparatesTheSurfaceIsNoPlug) {
  // A triangular bipyramid: the equator (0, 1, 2) bounds the north cap.
  const std::vector<IdTriangle> bipyramid = {{3, 0, 1}, {3, 1, 2}, {3, 2, 0}, {4, 1, 0}, {4, 2, 1}, {4, 0, 2}};
  EXPECT_TRUE(plugs_of({{0, 1, 2}}, {false}, bipyramid).empty());
}

TEST(TunnelPlugs, AHandleLongerThanTheSearchIsNoPlug) {
  // Around the tube of grid_torus(3, 200), from one side of the hole's rim to the other, is
  // farther than kPlugSearchTriangles triangles: a handle of the sampled surface, not noise.
  const auto [torus, hole] = torus_with_a_triangular_hole(200);
  EXPECT_TRUE(plugs_of({hole}, {false}, ids(torus)).empty());
}

TEST(TunnelPlugs, AMouthOnATouchingVertexIsNoPlug) {
  // A second torus glued at one rim vertex: that vertex has two fans, and the rim is no cycle of
  // the surface the split makes.
  auto [torus, hole] = torus_with_a_triangular_hole(6);
  Mesh other = grid_torus(3, 6);
  const std::uint32_t offset = static_cast<std::uint32_t>(torus.vertices.size());
  for (Triangle t : other.triangles) {
    for (std::uint32_t& v : t) v = v == 0 ? hole[0] : v + offset;
    torus.triangles.push_back(t);
  }
  EXPECT_TRUE(plugs_of({hole}, {false}, ids(torus)).empty());
}

}  // namespace
}  // namespace convect::core
