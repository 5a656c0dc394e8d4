// PatchWriter's split mode writes what core::split_non_manifold makes of the whole mesh, in
// whatever order the vertices retire; the plain mode writes the patches as they are.
#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <random>
#include <set>

#include "convect/core/manifold_split.hpp"
#include "convect/core/mesh_io.hpp"
#include "convect/core/mesh_quality.hpp"
#include "convect/core/surface_normals.hpp"
#include "convect/streaming/patch_writer.hpp"
#include "core/io/io_test_support.hpp"
#include "core/mesh/test_meshes.hpp"

namespace convect::test {
namespace {

using core::Mesh;
using core::Vec3;
using Vec3Key = std::array<double, 3>;
using Key = std::array<Vec3Key, 3>;

/// A triangle by its corner coordinates, rotated to start at the smallest (orientation kept).
Key key_of(const Mesh& m, const core::Triangle& t) {
  Key k;
  for (int i = 0; i < 3; ++i) {
    const Vec3& v = m.vertices[t[i]];
    k[i] = {v.x, v.y, v.z};
  }
  std::rotate(k.begin(), std::min_element(k.begin(), k.end()), k.end());
  return k;
}

std::multiset<Key> triangle_set(const Mesh& m) {
  std::multiset<Key> out;
  for (const core::Triangle& t : m.triangles) out.insert(key_of(m, t));
  return out;
}

/// Each vertex by its position and the triangles around it (by key_of, sorted): two meshes split
/// alike give the same.
std::multiset<std::pair<Vec3Key, std::vector<Key>>> fans_of(const Mesh& m) {
  std::vector<std::vector<Key>> around(m.vertices.size());
  for (const core::Triangle& t : m.triangles)
    for (std::uint32_t v : t) around[v].push_back(key_of(m, t));
  std::multiset<std::pair<Vec3Key, std::vector<Key>>> out;
  for (std::size_t v = 0; v < m.vertices.size(); ++v) {
    if (around[v].empty()) continue;
    std::sort(around[v].begin(), around[v].end());
    out.insert({{m.vertices[v].x, m.vertices[v].y, m.vertices[v].z}, around[v]});
  }
  return out;
}

/// Triangles and normals of `m` by position: a vertex a triangle uses with its normal, a triangle by key_of.
std::pair<std::multiset<Key>, std::multiset<std::array<double, 6>>> oriented(const Mesh& m) {
  std::vector<bool> used(m.vertices.size(), false);
  for (const core::Triangle& t : m.triangles)
    for (std::uint32_t v : t) used[v] = true;
  std::multiset<std::array<double, 6>> normals;
  for (std::size_t i = 0; i < m.vertices.size(); ++i)
    if (used[i])
      normals.insert({m.vertices[i].x, m.vertices[i].y, m.vertices[i].z, m.normals[i].x, m.normals[i].y, m.normals[i].z});
  return {triangle_set(m), normals};
}

/// All of `m`'s vertices and triangles in one patch.
streaming::Patch whole(const Mesh& m) {
  streaming::Patch p;
  for (std::uint64_t i = 0; i < m.vertices.size(); ++i) p.new_vertices.push_back({i, m.vertices[i]});
  for (const core::Triangle& t : m.triangles) p.triangles.push_back({t[0], t[1], t[2]});
  return p;
}

/// `m` as patches: all vertices and triangles at once, then retirements in `order`, a few per
/// patch.
Mesh written(const Mesh& m, const std::vector<std::uint64_t>& order, bool split, const core::test::TempDir& dir) {
  const std::string path = dir.file("out.ply");
  streaming::PatchWriter w(path, core::MeshFormat::ply_binary, split);
  w.take(whole(m));
  for (std::size_t i = 0; i < order.size(); i += 3) {
    streaming::Patch p;
    for (std::size_t k = i; k < std::min(order.size(), i + 3); ++k) p.retired.push_back(order[k]);
    w.take(p);
  }
  w.finish();
  return core::read_mesh(path);
}

/// `input` written in split mode in `rounds` random retirement orders (seeded): each output,
/// with its round, to `check`, after checking that it is split as core::split_non_manifold
/// splits the whole mesh (`expected`).
template <class Check>
void in_random_retirement_orders(const Mesh& input, const Mesh& expected, unsigned seed, int rounds,
                                 const Check& check) {
  const auto expected_fans = fans_of(expected);
  std::vector<std::uint64_t> order(input.vertices.size());
  std::iota(order.begin(), order.end(), 0);
  std::mt19937 rng(seed);
  core::test::TempDir dir;
  for (int round = 0; round < rounds; ++round) {
    std::shuffle(order.begin(), order.end(), rng);
    const Mesh got = written(input, order, true, dir);
    EXPECT_TRUE(fans_of(got) == expected_fans) << "round " << round;
    check(got, round);
  }
}

/// Two tetrahedra sharing an edge and a third touching them at a vertex: non-manifold at an
/// edge and at a vertex.
Mesh touching_solids() {
  Mesh m = core::join(core::tetrahedron({0, 0, 0}, {0, 0, 1}, {1, 0, 0}, {0, 1, 0}),
                      core::tetrahedron({0, 0, 0}, {0, 0, 1}, {-1, 0, 0}, {0, -1, 0}));
  m = core::join(m, core::tetrahedron({0, 0, 1}, {0.5, 0.5, 2}, {-0.5, 0.5, 2}, {0, -0.5, 2}));
  for (core::Triangle& t : m.triangles)
    for (std::uint32_t& v : t) v = v == 4 ? 0 : v == 5 || v == 8 ? 1 : v;
  return m;
}

TEST(PatchWriter, SplitEqualsTheWholeMeshSplitInEveryRetirementOrder) {
  const Mesh input = touching_solids();
  Mesh expected = input;
  core::split_non_manifold(expected);
  ASSERT_GT(expected.vertices.size(), input.vertices.size());
  in_random_retirement_orders(input, expected, 5, 6, [&](const Mesh& got, int round) {
    const core::MeshQuality q = core::evaluate_mesh(got);
    EXPECT_EQ(got.vertices.size(), q.vertices) << "round " << round;  // no unused vertex written
    EXPECT_EQ(q.vertices, expected.vertices.size() - 3);  // the unused glued-away corners
    EXPECT_EQ(q.non_manifold_edges + q.non_manifold_vertices, 0u);
    EXPECT_EQ(q.components, 3u);
  });
}

TEST(PatchWriter, SqueezedTubesOpenAsInCoreInEveryRetirementOrder) {
  // A pinched edge needs the fans of both its ends: whichever retires first waits for the other.
  for (int kind : {0, 1, 2}) {
    const bool torn = kind == 1;
    const Mesh input = kind == 2 ? core::pinched_torus_and_tetrahedron() : core::pinched_torus(torn);
    Mesh expected = input;
    ASSERT_EQ(core::split_non_manifold(expected).pinched_edges, 1u);
    in_random_retirement_orders(input, expected, 7, 8, [&](const Mesh& got, int round) {
      const core::MeshQuality q = core::evaluate_mesh(got);
      EXPECT_EQ(q.non_manifold_edges + q.non_manifold_vertices, 0u) << "mesh " << kind << ", round " << round;
      EXPECT_EQ(q.boundary_edges, torn ? 3u : 0u);
    });
  }
}

TEST(PatchWriter, TangledEdgeIsUntangledAsInCoreInEveryRetirementOrder) {
  // Its two ends and the far ends of the shared edges at them must all have retired: whichever
  // comes first waits.
  const Mesh input = core::tangled_edge();
  Mesh expected = input;
  ASSERT_EQ(core::split_non_manifold(expected).untangled_edges, 1u);
  in_random_retirement_orders(input, expected, 11, 12, [&](const Mesh& got, int round) {
    EXPECT_EQ(core::evaluate_mesh(got).non_manifold_edges, 0u) << "round " << round;
  });
}

/// `m` as a scanner's patches: patch k announces vertex k with the triangles whose last vertex
/// it is, and retires the vertices whose triangles all came `delay` patches ago or more; so
/// vertices are written, and their records reused, while triangles on them still wait.
Mesh streamed(const Mesh& m, std::size_t delay, const core::test::TempDir& dir) {
  std::vector<std::size_t> last(m.vertices.size(), 0);  // the patch of a vertex's last triangle
  std::vector<std::vector<core::Triangle>> by_patch(m.vertices.size());
  for (const core::Triangle& t : m.triangles) {
    const std::uint32_t k = *std::max_element(t.begin(), t.end());
    by_patch[k].push_back(t);
    for (std::uint32_t v : t) last[v] = std::max<std::size_t>(last[v], k);
  }
  for (std::size_t v = 0; v < last.size(); ++v) last[v] = std::max(last[v], v);
  const std::string path = dir.file("streamed.ply");
  streaming::PatchWriter w(path, core::MeshFormat::ply_binary, true);
  for (std::size_t k = 0; k < m.vertices.size() + delay; ++k) {
    streaming::Patch p;
    if (k < m.vertices.size()) {
      p.new_vertices.push_back({k, m.vertices[k]});
      for (const core::Triangle& t : by_patch[k]) p.triangles.push_back({t[0], t[1], t[2]});
    }
    for (std::size_t v = 0; v < last.size(); ++v)
      if (last[v] + delay == k) p.retired.push_back(v);
    w.take(p);
  }
  w.finish();
  return core::read_mesh(path);
}

TEST(PatchWriter, StreamedVerticesSplitAsTheWholeMesh) {
  for (const Mesh& input : {core::grid_torus(12, 8), core::pinched_torus(false), core::pinched_torus_and_tetrahedron(),
                            core::tangled_edge(), touching_solids()}) {
    Mesh expected = input;
    core::split_non_manifold(expected);
    core::test::TempDir dir;
    for (std::size_t delay : {0, 1, 5}) {
      const Mesh got = streamed(input, delay, dir);
      EXPECT_TRUE(fans_of(got) == fans_of(expected)) << input.vertices.size() << " vertices, delay " << delay;
      EXPECT_TRUE(triangle_set(got) == triangle_set(expected));
    }
  }
}

TEST(PatchWriter, SplitWritesTheInCoreNormals) {
  // The streamed vertices, each with its normal, are those of the whole mesh split and given
  // core::vertex_normals (same bits: the PLY file stores both as floats).
  const Mesh input = touching_solids();
  Mesh expected = input;
  core::split_non_manifold(expected);
  expected.normals = core::vertex_normals(expected);
  core::test::TempDir dir;
  core::write_mesh(dir.file("expected.ply"), expected, core::MeshFormat::ply_binary);
  const Mesh want = core::read_mesh(dir.file("expected.ply"));
  std::vector<std::uint64_t> order(input.vertices.size());
  std::iota(order.begin(), order.end(), 0);
  std::reverse(order.begin(), order.end());
  const Mesh got = written(input, order, true, dir);
  ASSERT_EQ(got.normals.size(), got.vertices.size());
  EXPECT_TRUE(oriented(got).second == oriented(want).second);
  // Every vertex written has triangles.
  EXPECT_EQ(oriented(got).second.size(), got.vertices.size());
}

TEST(PatchWriter, PlainModeKeepsTheVerticesShared) {
  const Mesh input = touching_solids();
  std::vector<std::uint64_t> order(input.vertices.size());
  std::iota(order.begin(), order.end(), 0);
  core::test::TempDir dir;
  const Mesh got = written(input, order, false, dir);
  EXPECT_TRUE(triangle_set(got) == triangle_set(input));
  EXPECT_EQ(core::evaluate_mesh(got).non_manifold_edges, 1u);
}

TEST(PatchWriter, UnretiredVerticesInSplitModeAreAnError) {
  core::test::TempDir dir;
  streaming::PatchWriter w(dir.file("out.ply"), core::MeshFormat::ply_binary, true);
  streaming::Patch p;
  p.new_vertices = {{0, {0, 0, 0}}, {1, {1, 0, 0}}, {2, {0, 1, 0}}};
  p.triangles = {{0, 1, 2}};
  p.retired = {0, 1};
  w.take(p);
  EXPECT_THROW(w.finish(), core::InvalidInput);
  streaming::Patch bad;
  bad.triangles = {{0, 1, 7}};
  EXPECT_THROW(w.take(bad), core::InvalidInput);
}

TEST(PatchWriter, AVertexWaitingForItsPinchedNeighbourTakesNoTriangle) {
  // Vertex 0 retires first of the squeezed tube's pinched edge and waits for vertex 6: it is
  // retired all the same, so a later triangle on it breaks the patch stream's rules.
  const Mesh input = core::pinched_torus(false);
  core::test::TempDir dir;
  streaming::PatchWriter w(dir.file("out.ply"), core::MeshFormat::ply_binary, true);
  streaming::Patch first = whole(input);
  first.retired = {0};
  w.take(first);
  streaming::Patch late;
  late.triangles = {{0, 1, 2}};
  EXPECT_THROW(w.take(late), core::InvalidInput);
}

TEST(PatchWriter, ATurnedSheetIsWrittenReversedUnlessItSharesAFan) {
  // A strip of three triangles; the first two marked as sheet 1, written in parts, then turned
  // once complete. Apart from the third (a vertex between them), the two are written reversed
  // with their vertices' normals turned, as in-core would write them facing the other way; joined
  // to the third across an edge (one fan around two of their vertices), turning them alone would
  // leave that fan facing two ways: they stay as written.
  for (bool joined : {false, true}) {
    Mesh input{{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0.2}, {2, 1, 0}, {2, 0, 0.1}}, {}, {{0, 1, 2}, {1, 3, 2}, {1, 5, 4}}};
    if (joined) input.triangles[2] = {1, 5, 3};
    core::test::TempDir dir;
    const std::string path = dir.file("out.ply");
    streaming::PatchWriter w(path, core::MeshFormat::ply_binary, true);
    streaming::Patch first = whole(input);
    first.triangles.resize(1);
    first.triangle_sheets = {1};
    streaming::Patch second;
    second.triangles = {{1, 3, 2}, {input.triangles[2][0], input.triangles[2][1], input.triangles[2][2]}};
    second.triangle_sheets = {1};  // the third: none
    for (std::uint64_t v = 0; v < input.vertices.size(); ++v) second.retired.push_back(v);
    second.turned_sheets = {1};
    w.take(first);
    w.take(second);
    w.finish();
    EXPECT_EQ(w.turned_sheets(), joined ? 0u : 1u);
    Mesh expected = input;
    if (!joined)
      for (int i = 0; i < 2; ++i) std::swap(expected.triangles[i][1], expected.triangles[i][2]);
    core::split_non_manifold(expected);
    expected.normals = core::vertex_normals(expected);
    core::write_mesh(dir.file("expected.ply"), expected, core::MeshFormat::ply_binary);  // normals as floats
    EXPECT_TRUE(oriented(core::read_mesh(path)) == oriented(core::read_mesh(dir.file("expected.ply")))) << joined;
  }
}

}  // namespace
}  // namespace convect::test
