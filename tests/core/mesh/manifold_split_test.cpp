// split_non_manifold on meshes whose manifold form is known: solids touching at an edge or a
// vertex come apart, a manifold mesh is left alone.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>

#include "convect/core/manifold_split.hpp"
#include "convect/core/mesh_quality.hpp"
#include "core/mesh/test_meshes.hpp"

namespace convect::core {
namespace {

void expect_manifold(const Mesh& m) {
  const MeshQuality q = evaluate_mesh(m);
  EXPECT_EQ(q.non_manifold_edges, 0u);
  EXPECT_EQ(q.non_manifold_vertices, 0u);
  EXPECT_EQ(q.inconsistent_edges, 0u);
}

/// Splits `m`, whose one non-manifold edge is pinched (pinch_pairs), and checks that the result is
/// manifold; returns the split's counts.
SplitCounts split_pinched_edge(Mesh& m) {
  EXPECT_EQ(evaluate_mesh(m).non_manifold_edges, 1u);
  const SplitCounts c = split_non_manifold(m);
  EXPECT_EQ(c.pinched_edges, 1u);
  EXPECT_EQ(c.remaining_non_manifold_edges, 0u);
  expect_manifold(m);
  return c;
}

TEST(ManifoldSplit, SolidsSharingAnEdgeComeApart) {
  // Two tetrahedra on either side of the z axis, sharing the edge (0,0,0)-(0,0,1).
  Mesh m = join(tetrahedron({0, 0, 0}, {0, 0, 1}, {1, 0, 0}, {0, 1, 0}),
                tetrahedron({0, 0, 0}, {0, 0, 1}, {-1, 0, 0}, {0, -1, 0}));
  for (Triangle& t : m.triangles)  // glue the shared edge: vertices 4, 5 are 0, 1
    for (std::uint32_t& v : t) v = v == 4 ? 0 : v == 5 ? 1 : v;
  ASSERT_EQ(evaluate_mesh(m).non_manifold_edges, 1u);
  const double volume = evaluate_mesh(m).signed_volume;
  const SplitCounts c = split_non_manifold(m);
  EXPECT_EQ(c.paired_edges, 1u);
  EXPECT_EQ(c.added_vertices, 2u);
  EXPECT_EQ(c.remaining_non_manifold_edges, 0u);
  expect_manifold(m);
  const MeshQuality q = evaluate_mesh(m);
  EXPECT_EQ(q.components, 2u);
  EXPECT_EQ(q.euler_characteristic, 4);  // two spheres
  EXPECT_EQ(q.boundary_edges, 0u);
  EXPECT_DOUBLE_EQ(q.signed_volume, volume);
}

TEST(ManifoldSplit, FourSolidsAroundOneEdge) {
  // Four tetrahedra in the four quadrants around the z axis: eight triangles on the edge,
  // paired into four sheets.
  Mesh m;
  const Vec3 dirs[4] = {{1, 0, 0}, {0, 1, 0}, {-1, 0, 0}, {0, -1, 0}};
  for (int i = 0; i < 4; ++i) {
    Mesh t = tetrahedron({0, 0, 0}, {0, 0, 1}, dirs[i], dirs[(i + 1) % 4]);
    // Shrink the far corners a little so that neighbours share only the axis.
    t.vertices[2] = {0.9 * t.vertices[2].x + 0.1 * t.vertices[3].x, 0.9 * t.vertices[2].y + 0.1 * t.vertices[3].y, 0};
    t.vertices[3] = {0.1 * t.vertices[2].x + 0.9 * t.vertices[3].x, 0.1 * t.vertices[2].y + 0.9 * t.vertices[3].y, 0};
    m = join(m, t);
  }
  for (Triangle& t : m.triangles)
    for (std::uint32_t& v : t) v = v % 4 == 0 ? 0 : v % 4 == 1 ? 1 : v;
  ASSERT_EQ(evaluate_mesh(m).non_manifold_edges, 1u);
  const SplitCounts c = split_non_manifold(m);
  EXPECT_EQ(c.remaining_non_manifold_edges, 0u);
  EXPECT_EQ(c.added_vertices, 6u);
  expect_manifold(m);
  EXPECT_EQ(evaluate_mesh(m).components, 4u);
  EXPECT_EQ(evaluate_mesh(m).euler_characteristic, 8);
}

TEST(ManifoldSplit, ATubeSqueezedToAnEdgeOpensAgain) {
  // One fan at each end of the edge holds its four triangles: copying vertices per fan cannot
  // part them; pairing the triangles the other way gives back the torus.
  Mesh m = pinched_torus(false);
  const SplitCounts c = split_pinched_edge(m);
  EXPECT_EQ(c.paired_edges, 1u);
  EXPECT_EQ(c.added_vertices, 2u);
  const MeshQuality q = evaluate_mesh(m);
  EXPECT_EQ(q.boundary_edges, 0u);
  EXPECT_EQ(q.components, 1u);
  EXPECT_EQ(q.euler_characteristic, 0);
}

TEST(ManifoldSplit, ASheetRimOnASqueezedTubeComesOff) {
  // Three triangles on the edge, one fan at each end: the lone one is paired with the one it
  // continues, and the third becomes the rim of a hole.
  Mesh m = pinched_torus(true);
  split_pinched_edge(m);
  const MeshQuality q = evaluate_mesh(m);
  EXPECT_EQ(q.boundary_edges, 3u);
  EXPECT_EQ(q.components, 1u);
  EXPECT_EQ(q.euler_characteristic, -1);
}

TEST(ManifoldSplit, ASqueezedTubeOpensBesideAnotherSolidOnTheEdge) {
  // Six triangles on the edge: the tetrahedron's two have fans of their own, the tube's four are
  // one fan at each end, and only they are paired the other way.
  Mesh m = pinched_torus_and_tetrahedron();
  split_pinched_edge(m);
  const MeshQuality q = evaluate_mesh(m);
  EXPECT_EQ(q.boundary_edges, 0u);
  EXPECT_EQ(q.components, 2u);
  EXPECT_EQ(q.euler_characteristic, 2);  // a torus and a sphere
}

TEST(ManifoldSplit, ATunnelPluggedOnBothSidesBecomesASphere) {
  // The hole's triangle written both ways (tunnel_plugs.hpp): at each of its edges each copy is
  // paired with the torus face it faces, which cuts the tube's inner wall along the hole's rim.
  auto [m, hole] = torus_with_a_triangular_hole(6);
  m.triangles.push_back(hole);
  m.triangles.push_back({hole[0], hole[2], hole[1]});
  ASSERT_EQ(evaluate_mesh(m).non_manifold_edges, 3u);
  const SplitCounts c = split_non_manifold(m);
  EXPECT_EQ(c.paired_edges, 3u);
  EXPECT_EQ(c.remaining_non_manifold_edges, 0u);
  EXPECT_EQ(c.added_vertices, 3u);  // the rim, once on each side
  expect_manifold(m);
  const MeshQuality q = evaluate_mesh(m);
  EXPECT_EQ(q.boundary_edges, 0u);
  EXPECT_EQ(q.duplicate_triangles, 0u);
  EXPECT_EQ(q.components, 1u);
  EXPECT_EQ(q.euler_characteristic, 2);
}

TEST(ManifoldSplit, SolidsSharingAVertexComeApart) {
  Mesh m = join(tetrahedron(), tetrahedron({-1, -1, -1}));
  for (Triangle& t : m.triangles)
    for (std::uint32_t& v : t)
      if (v == 7) v = 0;
  ASSERT_EQ(evaluate_mesh(m).non_manifold_vertices, 1u);
  const SplitCounts c = split_non_manifold(m);
  EXPECT_EQ(c.paired_edges, 0u);
  EXPECT_EQ(c.added_vertices, 1u);
  expect_manifold(m);
  EXPECT_EQ(evaluate_mesh(m).components, 2u);
}

TEST(ManifoldSplit, ManifoldMeshIsLeftAlone) {
  Mesh m = grid_torus(16, 8);
  const Mesh before = m;
  const SplitCounts c = split_non_manifold(m);
  EXPECT_EQ(c.paired_edges + c.added_vertices + c.remaining_non_manifold_edges, 0u);
  EXPECT_EQ(m.triangles, before.triangles);
  EXPECT_EQ(m.vertices.size(), before.vertices.size());
}

TEST(ManifoldSplit, InconsistentNeighboursAreCut) {
  // A square whose second triangle is flipped: the two do not continue each other, so the
  // shared edge's vertices are duplicated and the result is two consistent pieces.
  Mesh m = square(0);
  std::swap(m.triangles[1][1], m.triangles[1][2]);
  m.normals.assign(m.vertices.size(), {0, 0, 1});
  const SplitCounts c = split_non_manifold(m);
  EXPECT_EQ(c.added_vertices, 2u);
  EXPECT_EQ(m.normals.size(), m.vertices.size());
  const MeshQuality q = evaluate_mesh(m);
  EXPECT_EQ(q.inconsistent_edges, 0u);
  EXPECT_EQ(q.components, 2u);
  EXPECT_EQ(q.boundary_edges, 6u);
}

TEST(ManifoldSplit, AnEdgeWhoseFanPassesItThreeTimesIsUntangled) {
  // No pinch, and paired by angle (continuing_pairs) the edge keeps four triangles between the
  // same fans; paired another way, the fans at both ends pass it at most twice.
  Mesh m = tangled_edge();
  const Mesh before = m;
  ASSERT_EQ(evaluate_mesh(m).non_manifold_edges, 1u);
  const SplitCounts c = split_non_manifold(m);
  EXPECT_EQ(c.untangled_edges, 1u);
  EXPECT_EQ(c.remaining_non_manifold_edges, 0u);
  expect_manifold(m);
  ASSERT_EQ(m.triangles.size(), before.triangles.size());
  for (std::size_t t = 0; t < m.triangles.size(); ++t)  // the same corners, in the same order
    for (int k = 0; k < 3; ++k) EXPECT_EQ(m.vertices[m.triangles[t][k]], before.vertices[before.triangles[t][k]]);
}

TEST(ManifoldSplit, PairingsComeInAnOrderSetByTheApexes) {
  // Six triangles around an edge, three each way, two of them on one apex (a triangle written on
  // both sides): 6 pairings. Listed in another order, or seen from the other end (every direction
  // reversed), the same pairings come in the same order.
  const Vec3 a{0, 0, -1}, b{0, 0, 1};
  std::vector<EdgeTriangle> around;
  for (int k = 0; k < 6; ++k) around.push_back({k % 2 == 0, {std::cos(k * 1.1), std::sin(k * 1.1), 0.1 * k}});
  around[0].apex = around[3].apex;  // 0 forward, 3 backward, first by apex
  // Each pairing as the pairs of the triangles' indices in `around` (name: of each index in the list).
  auto named = [](const std::vector<std::vector<std::pair<std::size_t, std::size_t>>>& pairings,
                  const std::vector<std::size_t>& name) {
    std::vector<std::vector<std::pair<std::size_t, std::size_t>>> out;
    for (const auto& pairs : pairings) {
      out.emplace_back();
      for (const auto& [x, y] : pairs) out.back().emplace_back(std::minmax(name[x], name[y]));
      std::sort(out.back().begin(), out.back().end());
    }
    return out;
  };
  const auto first = named(orientable_pairings(a, b, around), {0, 1, 2, 3, 4, 5});
  ASSERT_EQ(first.size(), 6u);
  const std::vector<std::size_t> order{3, 0, 5, 1, 4, 2};
  std::vector<EdgeTriangle> shuffled;
  for (std::size_t k : order) shuffled.push_back(around[k]);
  EXPECT_EQ(named(orientable_pairings(a, b, shuffled), order), first);
  for (EdgeTriangle& t : shuffled) t.forward = !t.forward;
  EXPECT_EQ(named(orientable_pairings(b, a, shuffled), order), first);
  for (const auto& pairs : orientable_pairings(a, b, around))
    for (const auto& [backward, forward] : pairs) EXPECT_TRUE(!around[backward].forward && around[forward].forward);
}

TEST(ManifoldSplit, BothEndsOfAFlatFoldPairItsTrianglesAlike) {
  // Four triangles around a short edge, two sheets folded flat: the apexes of one backward and one
  // forward triangle lie on one ray from the edge (up to rounding), the other two nearly opposite.
  // Asked from either end, with the triangles in any order, continuing_pairs gives the same pairs
  // (the streaming writer asks each end; a difference left a vertex with two fans at 100M points).
  std::mt19937 random(7);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int trial = 0; trial < 20000; ++trial) {
    const Vec3 a{4 * u(random), 4 * u(random), 4 * u(random)};
    const Vec3 b{a.x + 1e-3 * u(random), a.y + 1e-3 * u(random), a.z + 1e-3 * u(random)};
    const Vec3 ray{u(random), u(random), u(random)};
    auto along = [&](double s, double jitter) {
      return Vec3{a.x + s * ray.x + jitter * u(random), a.y + s * ray.y + jitter * u(random),
                  a.z + s * ray.z + jitter * u(random)};
    };
    const double s1 = 1e-3 * (1 + u(random)), s2 = 1e-3 * (1 + u(random));
    const std::vector<EdgeTriangle> around{
        {false, along(s1, 0)}, {true, along(-s2, 1e-4)}, {true, along(s2, 0)}, {false, along(-s1, 1e-4)}};
    std::vector<std::size_t> order(4);  // the other end's listing: around[order[k]], reversed
    std::iota(order.begin(), order.end(), 0);
    std::shuffle(order.begin(), order.end(), random);
    std::vector<EdgeTriangle> other;
    for (std::size_t k : order) other.push_back({!around[k].forward, around[k].apex});
    auto unordered = [](std::vector<std::pair<std::size_t, std::size_t>> pairs, const std::vector<std::size_t>& name) {
      for (auto& [x, y] : pairs) std::tie(x, y) = std::minmax(name[x], name[y]);
      std::sort(pairs.begin(), pairs.end());
      return pairs;
    };
    ASSERT_EQ(unordered(continuing_pairs(b, a, other), order), unordered(continuing_pairs(a, b, around), {0, 1, 2, 3}))
        << "trial " << trial;
  }
}

}  // namespace
}  // namespace convect::core
