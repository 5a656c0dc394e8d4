// The convection on thin parts (paper 000 section 3.2, thin_parts.hpp), checked against a
// brute-force fixpoint of its definition, and `--open` (ThinParts::convect) end to end.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <tuple>

#include "convect/core/convection.hpp"
#include "convect/core/delaunay_insertion.hpp"
#include "convect/core/mesh_io.hpp"
#include "convect/core/mesh_quality.hpp"
#include "convect/core/reconstruct.hpp"
#include "convect/core/thin_parts.hpp"
#include "test_points.hpp"

namespace convect::test {
namespace {

using core::IdTriangle;

TEST(ThinParts, EdgeIndexNumbersEdgesInOrderAndGrows) {
  // Room for one edge, then a thousand: numbers in insertion order, found again after growing.
  core::EdgeIndex index(1);
  std::mt19937 random(5);
  std::vector<std::uint64_t> keys;
  while (keys.size() < 1000) {
    const std::uint32_t a = random() % 5000, b = random() % 5000;
    if (a == b) continue;
    const std::uint64_t key = core::edge_key(a, b);
    if (std::find(keys.begin(), keys.end(), key) != keys.end()) continue;
    EXPECT_EQ(index.insert(key), keys.size());
    keys.push_back(key);
  }
  ASSERT_EQ(index.size(), keys.size());
  for (std::uint32_t n = 0; n < keys.size(); ++n) {
    EXPECT_EQ(index.find(keys[n]), n);
    EXPECT_EQ(index.insert(keys[n]), n);  // already there
    EXPECT_EQ(index.key(n), keys[n]);
  }
  EXPECT_EQ(index.find(core::edge_key(6000, 6001)), core::EdgeIndex::kNone);
}

/// Random triangles on `vertices` ids, many sharing edges, some repeated.
std::vector<IdTriangle> random_triangles(std::size_t count, std::uint32_t vertices, std::uint32_t seed) {
  std::mt19937 random(seed);
  std::vector<IdTriangle> out;
  while (out.size() < count) {
    const IdTriangle t{std::uint32_t(random() % vertices), std::uint32_t(random() % vertices),
                       std::uint32_t(random() % vertices)};
    if (t[0] == t[1] || t[1] == t[2] || t[2] == t[0]) continue;
    out.push_back(t);
    if (random() % 10 == 0) out.push_back({t[1], t[0], t[2]});
  }
  return out;
}

TEST(ThinParts, TriangleEdgesNumberTheEdgesByKeyAndListTheirTriangles) {
  const std::vector<IdTriangle> triangles = random_triangles(20000, 3000, 3);
  std::map<std::uint64_t, std::vector<std::uint32_t>> expected;  // by key: the triangles, increasing
  for (std::uint32_t i = 0; i < triangles.size(); ++i)
    for (int k = 0; k < 3; ++k) expected[core::edge_key(triangles[i][k], triangles[i][(k + 1) % 3])].push_back(i);
  const core::TriangleEdges edges(triangles);
  ASSERT_EQ(edges.size(), expected.size());
  std::uint32_t e = 0;
  for (const auto& [key, on] : expected) {
    EXPECT_EQ(edges.key(e), key);
    EXPECT_EQ(edges.find(key), e);
    EXPECT_EQ(std::vector<std::uint32_t>(edges.on.begin() + edges.start[e], edges.on.begin() + edges.start[e + 1]), on);
    ++e;
  }
  for (std::uint32_t i = 0; i < triangles.size(); ++i)
    for (int k = 0; k < 3; ++k)
      EXPECT_EQ(edges.key(edges.edge_of[3 * i + k]), core::edge_key(triangles[i][k], triangles[i][(k + 1) % 3]));
  EXPECT_EQ(edges.find(core::edge_key(5000, 5001)), core::TriangleEdges::kNone);
  // Across each side: the other triangle where the edge has exactly two.
  const std::vector<std::uint32_t> across = edges.across();
  for (std::uint32_t i = 0; i < triangles.size(); ++i)
    for (int k = 0; k < 3; ++k) {
      const std::vector<std::uint32_t>& on = expected.at(core::edge_key(triangles[i][k], triangles[i][(k + 1) % 3]));
      EXPECT_EQ(across[3 * i + k], on.size() != 2 ? core::TriangleEdges::kNone : on[0] == i ? on[1] : on[0]);
    }
}

TEST(ThinParts, TrianglesOrderedBySortedIdsAsAStableSortOrdersThem) {
  const std::vector<IdTriangle> triangles = random_triangles(20000, 300, 4);  // many alike
  std::vector<std::uint32_t> expected(triangles.size());
  for (std::uint32_t i = 0; i < expected.size(); ++i) expected[i] = i;
  std::stable_sort(expected.begin(), expected.end(), [&](std::uint32_t a, std::uint32_t b) {
    return core::sorted_ids(triangles[a]) < core::sorted_ids(triangles[b]);
  });
  EXPECT_EQ(core::order_by_sorted_ids(triangles), expected);
  EXPECT_TRUE(core::order_by_sorted_ids({}).empty());
}

TEST(ThinParts, OpensAcrossAnEdgeExactlyWhenTheOppositeAngleIsObtuse) {
  const Vec3 a{0, 0, 0}, b{2, 0, 0};
  EXPECT_TRUE(core::opens_across({a, b, Vec3{1, 0.5, 0}}, 0));   // inside the circle of diameter ab
  EXPECT_FALSE(core::opens_across({a, b, Vec3{1, 1, 0}}, 0));    // on it: a right angle
  EXPECT_FALSE(core::opens_across({a, b, Vec3{1, 1.5, 0}}, 0));  // outside
  EXPECT_FALSE(core::opens_across({a, b, Vec3{1, 0.5, 0}}, 1));  // edge b-c: the angle at a is acute
}

/// The definition by brute force: repeat until nothing changes, opening a kept thin facet across
/// an edge that no other kept thin facet and no surface facet has, when opens_across says so.
std::vector<bool> brute_force(const std::vector<IdTriangle>& thin, const std::vector<IdTriangle>& surface,
                              const std::vector<Vec3>& points) {
  auto has_edge = [](const IdTriangle& t, std::uint32_t a, std::uint32_t b) {
    for (int k = 0; k < 3; ++k)
      if ((t[k] == a && t[(k + 1) % 3] == b) || (t[k] == b && t[(k + 1) % 3] == a)) return true;
    return false;
  };
  std::vector<bool> kept(thin.size(), true);
  for (bool changed = true; changed;) {
    changed = false;
    for (std::size_t i = 0; i < thin.size(); ++i) {
      if (!kept[i]) continue;
      for (int k = 0; k < 3 && kept[i]; ++k) {
        const std::uint32_t a = thin[i][k], b = thin[i][(k + 1) % 3];
        std::size_t others = 0;
        for (std::size_t j = 0; j < thin.size(); ++j) others += j != i && kept[j] && has_edge(thin[j], a, b);
        for (const IdTriangle& s : surface) others += has_edge(s, a, b);
        if (others == 0 && core::opens_across({points[thin[i][0]], points[thin[i][1]], points[thin[i][2]]}, k)) {
          kept[i] = false;
          changed = true;
        }
      }
    }
  }
  return kept;
}

/// The raw result's thin and surface facets as input ids.
void raw_facets(const std::vector<Vec3>& points, double ratio, std::vector<IdTriangle>& thin,
                std::vector<IdTriangle>& surface) {
  core::Delaunay dt;
  core::insert_points(dt, points, nullptr, 0, nullptr, {});
  core::Convection c(dt, {ratio, 4});
  c.shrink();
  c.raw_surface([&](const core::RawTriangle& t) {
    (t.thin ? thin : surface).push_back({t.vertices[0]->info().id, t.vertices[1]->info().id, t.vertices[2]->info().id});
  });
}

TEST(ThinParts, SurvivorsAreTheDefinitionsFixpoint) {
  for (const auto& [points, ratio] : {std::pair{random_patch(500, 3, 0.01), 0.0},
                                       std::pair{random_on_torus(1500, 7, 1.0, 0.35, 0.002), 0.0},
                                       std::pair{dataset("triceratops.off"), 5.0}}) {
    std::vector<IdTriangle> thin, surface;
    raw_facets(points, ratio, thin, surface);
    ASSERT_GT(thin.size(), 10u);
    const std::vector<bool> got =
        core::surviving_thin_facets(thin, surface, [&](std::uint32_t id) { return points[id]; });
    const std::vector<bool> expected = brute_force(thin, surface, points);
    EXPECT_TRUE(got == expected);
    // Both outcomes occur: some facets open, some stay.
    EXPECT_GT(std::count(got.begin(), got.end(), false), 0);
    EXPECT_GT(std::count(got.begin(), got.end(), true), 0);
  }
}

TEST(ThinParts, SheetsAreOrientedConsistently) {
  // Two triangles of a square traversing their shared edge the same way: one is flipped, and the
  // square faces the positive side of the axis its normal leans on most, whatever way its
  // triangles came: up in z when tilted a little, toward -x when tilted steeply.
  for (const double tilt : {0.2, 3.0})
    for (const IdTriangle first : {IdTriangle{0, 1, 2}, IdTriangle{2, 1, 0}}) {
      // Ids 0 1 2 3 at (0, 0), (1, 0), (0, 1), (1, 1) in (x, y), z = tilt * x.
      const std::vector<Vec3> corners{{0, 0, 0}, {1, 0, tilt}, {0, 1, 0}, {1, 1, tilt}};
      std::vector<IdTriangle> square{{1, 2, 3}, first};
      core::orient_sheets(square, [&](std::uint32_t id) { return corners[id]; });
      const bool up = tilt < 1;  // normal of (0, 1, 2): (-tilt, 0, 1), leaning on z below 1, on -x above
      EXPECT_EQ(square[0], (up ? IdTriangle{0, 1, 2} : IdTriangle{0, 2, 1})) << tilt;
      EXPECT_EQ(square[1], (up ? IdTriangle{1, 3, 2} : IdTriangle{1, 2, 3})) << tilt;
    }
  // A random sheet's thin facets, written with arbitrary orientations by the raw result.
  const std::vector<Vec3> points = random_patch(800, 4, 0.01);
  std::vector<IdTriangle> thin, surface;
  raw_facets(points, 0, thin, surface);
  core::Mesh mesh{points, {}, {}};  // vertices, normals, triangles
  for (const IdTriangle& t : thin) mesh.triangles.push_back(t);
  ASSERT_GT(evaluate_mesh(mesh).inconsistent_edges, 0u);
  core::orient_sheets(mesh.triangles, [&](std::uint32_t id) { return points[id]; });
  EXPECT_EQ(evaluate_mesh(mesh).inconsistent_edges, 0u);
}

TEST(ThinParts, ANearlyClosedSheetFacesOutward) {
  // A unit box without its top (a cup; an object scanned with a hole): its normal, the missing
  // top's turned down, leans on -z, but it nearly closes (that normal is a fifth of its area), so
  // it faces outward, every triangle away from the box's center, whatever way its triangles came.
  const std::vector<Vec3> corners{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
  const std::vector<IdTriangle> faces{{0, 2, 1}, {0, 3, 2}, {0, 1, 5}, {0, 5, 4}, {1, 2, 6},
                                      {1, 6, 5}, {2, 3, 7}, {2, 7, 6}, {3, 0, 4}, {3, 4, 7}};
  auto position = [&](std::uint32_t id) { return corners[id]; };
  std::mt19937 rng(5);
  for (int round = 0; round < 8; ++round) {
    std::vector<IdTriangle> cup = faces;
    for (IdTriangle& t : cup)
      if (rng() % 2) std::swap(t[1], t[2]);
    std::shuffle(cup.begin(), cup.end(), rng);
    core::orient_sheets(cup, position);
    for (const IdTriangle& t : cup) {
      const Vec3 a = corners[t[0]], b = corners[t[1]], c = corners[t[2]];
      const Vec3 middle{(a.x + b.x + c.x) / 3 - 0.5, (a.y + b.y + c.y) / 3 - 0.5, (a.z + b.z + c.z) / 3 - 0.5};
      EXPECT_GT(core::dot(core::cross(core::sub(b, a), core::sub(c, a)), middle), 0) << round;
    }
  }
}

TEST(ThinParts, ASheetContinuesTheTrianglesWrittenAlongItsEdges) {
  // A strip of 2n triangles along x, the lower row of vertices 0, 2, 4, ... and the upper 1, 3,
  // 5, ...; triangles written before (parts of the sheet decided earlier) along its lower side.
  // All going one way: the strip continues them, whichever way its facets come in, each written
  // edge traversed backward. The left half's going one way and the right half's the other (two
  // parts decided apart): each end continues its own, and the two ways meet at one edge between.
  const std::uint32_t n = 6;
  std::vector<IdTriangle> strip;
  for (std::uint32_t i = 0; i < n; ++i) {
    strip.push_back({2 * i, 2 * i + 2, 2 * i + 1});
    strip.push_back({2 * i + 1, 2 * i + 2, 2 * i + 3});
  }
  auto position = [](std::uint32_t id) { return Vec3{double(id / 2), double(id % 2), 0}; };
  std::vector<Vec3> vertices;
  for (std::uint32_t id = 0; id < 2 * n + 2; ++id) vertices.push_back(position(id));
  for (bool split : {false, true})
    for (bool written_forward : {true, false}) {
      // Written along (2i, 2i + 2): forward from 2i to 2i + 2, or backward; split: the right half the other way.
      const core::EdgeDirection traversed = [&](std::uint32_t a, std::uint32_t b) {
        if (a % 2 || b % 2 || (a > b ? a - b : b - a) != 2) return 0;
        const bool right = std::min(a, b) >= n;
        const bool forward = (b > a) == (split && right ? !written_forward : written_forward);
        return forward ? 1 : -1;
      };
      for (bool flipped : {false, true}) {
        std::vector<IdTriangle> sheet = strip;
        if (flipped)
          for (IdTriangle& t : sheet) std::swap(t[1], t[2]);
        core::orient_sheets(sheet, position, traversed);
        std::size_t against = 0;
        for (const IdTriangle& t : sheet)
          for (int k = 0; k < 3; ++k) against += traversed(t[k], t[(k + 1) % 3]) > 0;
        EXPECT_EQ(against, 0u) << split << written_forward << flipped;
        EXPECT_EQ(evaluate_mesh(core::Mesh{vertices, {}, sheet}).inconsistent_edges, split ? 1u : 0u)
            << split << written_forward << flipped;
      }
    }
}

TEST(ThinParts, AMoebiusBandIsOrientedTheSameWhateverItsInput) {
  // No orientation is consistent across every edge: where the two paths around the band meet is
  // decided by the order of the walk, which must not depend on the order, rotation or
  // orientation the facets come in (the streamed sheets come in others than in-core).
  auto canonical = [](std::vector<IdTriangle> sheets) {
    for (IdTriangle& t : sheets) std::rotate(t.begin(), std::min_element(t.begin(), t.end()), t.end());
    std::sort(sheets.begin(), sheets.end());
    return sheets;
  };
  std::mt19937 rng(11);
  for (std::uint32_t n = 5; n <= 9; ++n)
    for (std::uint32_t w = 3; w <= 5; ++w) {
      // A band n quads long and w - 1 wide, its ends glued with a half twist.
      auto v = [&](std::uint32_t i, std::uint32_t r) { return i == n ? w - 1 - r : i * w + r; };
      std::vector<IdTriangle> band;
      for (std::uint32_t i = 0; i < n; ++i)
        for (std::uint32_t r = 0; r + 1 < w; ++r) {
          band.push_back({v(i, r), v(i + 1, r), v(i + 1, r + 1)});
          band.push_back({v(i, r), v(i + 1, r + 1), v(i, r + 1)});
        }
      // Any positions: the orientation of a band whose facets come in another order, rotation or
      // orientation must be the same.
      auto position = [](std::uint32_t id) { return Vec3{std::cos(id), std::sin(2.0 * id), 0.1 * id}; };
      std::vector<IdTriangle> expected = band;
      core::orient_sheets(expected, position);
      for (int round = 0; round < 20; ++round) {
        std::vector<IdTriangle> input = band;
        std::shuffle(input.begin(), input.end(), rng);
        for (IdTriangle& t : input) {
          std::rotate(t.begin(), t.begin() + rng() % 3, t.end());
          if (rng() % 2) std::swap(t[1], t[2]);
        }
        core::orient_sheets(input, position);
        EXPECT_EQ(canonical(input), canonical(expected)) << n << " by " << w << ", round " << round;
      }
    }
}

TEST(ThinParts, OpenPatchGivesADiscUnlessClosed) {
  // A nearly flat patch: the convection sweeps both sides, so the result is all thin facets.
  const std::vector<Vec3> points = random_patch(2000, 5, 0.0001);
  core::ReconstructionOptions o;
  o.thin_parts = core::ThinParts::drop;
  EXPECT_EQ(core::reconstruct(points, o).mesh.triangles.size(), 0u);  // dropped, as for volumes
  o.thin_parts = core::ThinParts::automatic;  // the default: one sheet, far above the threshold
  const core::Mesh automatic = core::reconstruct(points, o).mesh;
  o.thin_parts = core::ThinParts::convect;
  const core::Reconstruction r = core::reconstruct(points, o);
  EXPECT_EQ(automatic.triangles, r.mesh.triangles);
  const core::MeshQuality q = evaluate_mesh(r.mesh);
  EXPECT_GT(q.triangles, 3000u);
  EXPECT_EQ(q.components, 1u);
  EXPECT_EQ(q.euler_characteristic, 1);  // a disc
  EXPECT_GT(q.boundary_edges, 0u);
  EXPECT_EQ(q.non_manifold_edges, 0u);
  EXPECT_EQ(q.non_manifold_vertices, 0u);
  EXPECT_EQ(q.inconsistent_edges, 0u);
  EXPECT_EQ(r.stats.thin_kept, q.triangles);
}

TEST(ThinParts, SmallSheetsAreTheOnesDropped) {
  // Two separate triangles and a 10 by 10 grid of squares (200 facets): only the grid is a sheet
  // of 100 facets or more; a facet that did not survive counts for nothing.
  std::vector<core::IdTriangle> thin = {{0, 1, 2}, {3, 4, 5}};
  auto id = [](std::uint32_t i, std::uint32_t j) { return 10 + 11 * i + j; };
  for (std::uint32_t i = 0; i < 10; ++i)
    for (std::uint32_t j = 0; j < 10; ++j) {
      thin.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      thin.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  std::vector<bool> kept(thin.size(), true);
  core::keep_large_sheets(thin, core::TriangleEdges(thin), kept, 100);
  EXPECT_FALSE(kept[0]);
  EXPECT_FALSE(kept[1]);
  EXPECT_EQ(std::count(kept.begin(), kept.end(), true), 200);
  // With 101 of the grid's facets not surviving, the rest is a sheet of 99: dropped.
  std::vector<bool> fewer(thin.size(), true);
  for (std::size_t i = 2; i < 2 + 101; ++i) fewer[i] = false;
  core::keep_large_sheets(thin, core::TriangleEdges(thin), fewer, 100);
  EXPECT_EQ(std::count(fewer.begin(), fewer.end(), true), 0);
}

// A 10 by 10 grid of squares, two facets each (200): grid(i, j) is its vertex (i, j).
std::uint32_t grid(std::uint32_t i, std::uint32_t j) { return 10 + 11 * i + j; }

std::vector<core::IdTriangle> grid_sheet() {
  std::vector<core::IdTriangle> thin;
  for (std::uint32_t i = 0; i < 10; ++i)
    for (std::uint32_t j = 0; j < 10; ++j) {
      thin.push_back({grid(i, j), grid(i + 1, j), grid(i + 1, j + 1)});
      thin.push_back({grid(i, j), grid(i + 1, j + 1), grid(i, j + 1)});
    }
  return thin;
}

std::uint32_t no_others(std::uint32_t, std::uint32_t) { return 0; }

/// How many of `extra`, added to the grid, drop_sheet_fins drops (none of the grid's).
std::size_t fins_dropped(const std::vector<core::IdTriangle>& extra,
                         const std::function<std::uint32_t(std::uint32_t, std::uint32_t)>& others = no_others,
                         std::size_t min_triangles = 100) {
  std::vector<core::IdTriangle> thin = grid_sheet();
  thin.insert(thin.end(), extra.begin(), extra.end());
  std::vector<bool> kept(thin.size(), true);
  const core::TriangleEdges edges(thin);
  const std::size_t dropped = core::drop_sheet_fins(thin, edges, kept, core::count_on_edges(edges, others), min_triangles);
  EXPECT_EQ(std::count(kept.begin(), kept.begin() + 200, false), 0);
  EXPECT_EQ(std::count(kept.begin() + 200, kept.end(), false), static_cast<std::ptrdiff_t>(dropped));
  return dropped;
}

TEST(ThinParts, FinsOfASheetAreDropped) {
  // Off vertices 500, 501: a triangle on an inner edge of the grid, a strip of two, a triangle
  // across two diagonals of it (two such edges and a free one), two on the same edge.
  EXPECT_EQ(fins_dropped({{grid(4, 4), grid(5, 4), 500}}), 1u);
  EXPECT_EQ(fins_dropped({{grid(4, 4), grid(5, 4), 500}, {500, grid(5, 4), 501}}), 2u);
  EXPECT_EQ(fins_dropped({{grid(2, 2), grid(3, 3), grid(4, 4)}}), 1u);
  EXPECT_EQ(fins_dropped({{grid(4, 4), grid(5, 4), 500}, {grid(5, 4), grid(4, 4), 501}}), 2u);
  // Along the grid's rim the edge keeps one triangle without it: no fin, but part of the sheet.
  EXPECT_EQ(fins_dropped({{grid(0, 0), grid(1, 0), 500}}), 0u);
  // --open keeps every sheet whole (a minimum of 1 or 0).
  EXPECT_EQ(fins_dropped({{grid(4, 4), grid(5, 4), 500}}, no_others, 1), 0u);
}

TEST(ThinParts, OfPiecesStandingForOneAnotherTheFirstGoes) {
  // Three triangles on one edge and nothing else: the first by sorted ids goes, and the other two
  // keep the edge (keep_large_sheets drops such a sheet as a whole). Two on the grid's rim: one
  // goes, the other continues the rim. A piece of 100 facets is a sheet.
  std::vector<core::IdTriangle> thin = {{0, 1, 4}, {1, 0, 2}, {0, 1, 3}};
  std::vector<bool> kept(3, true);
  const core::TriangleEdges edges(thin);
  EXPECT_EQ(core::drop_sheet_fins(thin, edges, kept, core::count_on_edges(edges, no_others), 100), 1u);
  EXPECT_EQ(kept, (std::vector<bool>{true, false, true}));
  EXPECT_EQ(fins_dropped({{grid(0, 0), grid(1, 0), 500}, {grid(1, 0), grid(0, 0), 501}}), 1u);
  // A wing of `rows` by 10 squares off the grid's column 5, along its ten inner edges there.
  auto wing = [](std::uint32_t rows) {
    auto w = [](std::uint32_t r, std::uint32_t j) { return r == 0 ? grid(5, j) : 600 + 11 * r + j; };
    std::vector<core::IdTriangle> out;
    for (std::uint32_t r = 0; r < rows; ++r)
      for (std::uint32_t j = 0; j < 10; ++j) {
        out.push_back({w(r, j), w(r + 1, j), w(r + 1, j + 1)});
        out.push_back({w(r, j), w(r + 1, j + 1), w(r, j + 1)});
      }
    return out;
  };
  EXPECT_EQ(fins_dropped(wing(1)), 20u);
  EXPECT_EQ(fins_dropped(wing(4)), 80u);
  EXPECT_EQ(fins_dropped(wing(5)), 0u);
}

TEST(ThinParts, AFinOnTheSurfaceCountsItsTriangles) {
  // A sheet triangle whose edge (500, 501) the rest of the result has (others_on): dropped when
  // two triangles are there, kept when one is (the edge would be left free).
  auto on_hinge = [](std::uint32_t count) {
    return [=](std::uint32_t a, std::uint32_t b) { return std::minmax(a, b) == std::minmax(500u, 501u) ? count : 0u; };
  };
  EXPECT_EQ(fins_dropped({{500, 501, 502}}, on_hinge(2)), 1u);
  EXPECT_EQ(fins_dropped({{500, 501, 502}}, on_hinge(1)), 0u);
}

/// The facets of `extra` (none kept), added to the grid (all kept), that restore_rim_samples keeps again.
std::vector<core::IdTriangle> rim_restored(const std::vector<core::IdTriangle>& extra,
                                           const std::vector<core::IdTriangle>& also = {},
                                           const std::function<std::uint32_t(std::uint32_t, std::uint32_t)>& others = no_others) {
  std::vector<core::IdTriangle> thin = grid_sheet();
  thin.insert(thin.end(), extra.begin(), extra.end());
  std::vector<bool> kept(thin.size(), false);
  std::fill(kept.begin(), kept.begin() + 200, true);
  const std::size_t restored = core::restore_rim_samples(thin, kept, also, others);
  EXPECT_EQ(std::count(kept.begin(), kept.begin() + 200, false), 0);
  std::vector<core::IdTriangle> out;
  for (std::size_t i = 200; i < thin.size(); ++i)
    if (kept[i]) out.push_back(thin[i]);
  EXPECT_EQ(out.size(), restored);
  return out;
}

TEST(ThinParts, AFacetAloneHoldingARimSampleIsKeptAgain) {
  const core::IdTriangle ear{grid(1, 0), grid(0, 0), 500};  // on the rim edge (0,0)-(1,0), apex 500
  EXPECT_EQ(rim_restored({ear}), std::vector<core::IdTriangle>{ear});
  // A chain: the facet on the ear's edge (1,0)-500 holding sample 3 sorts first, and is kept
  // once the ear is.
  const core::IdTriangle next{500, grid(1, 0), 3};
  EXPECT_EQ(rim_restored({next, ear}), (std::vector<core::IdTriangle>{next, ear}));
  // Not an ear: on an inner edge of the grid; an apex the grid has; two edges of the rim; an edge
  // the rest of the result has; an edge or an apex on a triangle kept besides, in its piece.
  EXPECT_TRUE(rim_restored({{grid(4, 4), grid(5, 4), 500}}).empty());
  EXPECT_TRUE(rim_restored({{grid(1, 0), grid(0, 0), grid(5, 5)}}).empty());
  EXPECT_TRUE(rim_restored({{grid(0, 0), grid(1, 0), grid(2, 0)}}).empty());
  auto on_rim_edge = [](std::uint32_t a, std::uint32_t b) {
    return std::minmax(a, b) == std::minmax(grid(0, 0), grid(1, 0)) ? 1u : 0u;
  };
  EXPECT_TRUE(rim_restored({ear}, {}, on_rim_edge).empty());
  EXPECT_TRUE(rim_restored({ear}, {{grid(0, 0), grid(1, 0), 700}}).empty());
  EXPECT_TRUE(rim_restored({ear}, {{grid(0, 0), 500, 900}}).empty());
  // A triangle meeting the ear at its apex alone is another piece's: the sample is the ear's.
  EXPECT_EQ(rim_restored({ear}, {{500, 900, 901}}), std::vector<core::IdTriangle>{ear});
  // Of two facets for one sample, the first by sorted ids.
  const core::IdTriangle other{grid(2, 0), grid(1, 0), 500};
  EXPECT_EQ(rim_restored({other, ear}), std::vector<core::IdTriangle>{ear});
}

TEST(ThinParts, RimSamplesComeBackWhateverTheFacetOrder) {
  // The grid's four rims with an ear on every edge, and a second facet on each ear's apex: the
  // same facets kept again under shuffles, rotations and flips of the input.
  std::vector<core::IdTriangle> extra;
  std::uint32_t apex = 1000;
  for (std::uint32_t k = 0; k < 10; ++k) {
    for (const auto& [a, b] : {std::pair{grid(k, 0), grid(k + 1, 0)}, std::pair{grid(10, k), grid(10, k + 1)},
                               std::pair{grid(k + 1, 10), grid(k, 10)}, std::pair{grid(0, k + 1), grid(0, k)}}) {
      extra.push_back({b, a, apex});
      extra.push_back({a, apex, apex + 1});  // holds apex + 1 once the ear is back
      apex += 2;
    }
  }
  const std::vector<core::IdTriangle> expected = rim_restored(extra);
  EXPECT_EQ(expected.size(), 80u);
  std::mt19937 random(11);
  for (int round = 0; round < 5; ++round) {
    std::vector<core::IdTriangle> shuffled = extra;
    std::shuffle(shuffled.begin(), shuffled.end(), random);
    for (core::IdTriangle& t : shuffled) {
      std::rotate(t.begin(), t.begin() + random() % 3, t.end());
      if (random() % 2) std::swap(t[0], t[1]);
    }
    std::vector<core::IdTriangle> got = rim_restored(shuffled);
    for (core::IdTriangle& t : got) t = core::sorted_ids(t);
    std::vector<core::IdTriangle> want = expected;
    for (core::IdTriangle& t : want) t = core::sorted_ids(t);
    std::sort(got.begin(), got.end());
    std::sort(want.begin(), want.end());
    EXPECT_EQ(got, want);
  }
}

TEST(ThinParts, EverySampleOfAnOpenScanIsOnItsSurface) {
  // A 20k scan of the shark (open, no noise): the convection on thin parts opened facets at the
  // sheet's rim that alone held 13 of its samples, kept again now. With --open every sample is a
  // vertex of the output; by default all but those of the fins dropped (here one, at a rim
  // corner: a lone triangle on an edge of three); the output stays manifold.
  const core::Mesh shark = core::read_mesh(std::string(CONVECT_DATASETS_DIR) + "/mech-holes-shark.off");
  const std::vector<Vec3> points = core::sample_surface(shark, 20000, 1);
  for (core::ThinParts thin : {core::ThinParts::convect, core::ThinParts::automatic}) {
    core::ReconstructionOptions o;
    o.thin_parts = thin;
    const core::Reconstruction r = core::reconstruct(points, o);
    EXPECT_GT(r.stats.rim_samples, 0u);
    std::vector<Vec3> vertices = r.mesh.vertices;
    auto less = [](const Vec3& a, const Vec3& b) { return std::tie(a.x, a.y, a.z) < std::tie(b.x, b.y, b.z); };
    std::sort(vertices.begin(), vertices.end(), less);
    std::size_t missing = 0;
    for (const Vec3& p : points) missing += !std::binary_search(vertices.begin(), vertices.end(), p, less);
    EXPECT_LE(missing, r.stats.sheet_fins);
    if (thin == core::ThinParts::convect) {
      EXPECT_EQ(missing, 0u);
    }
    const core::MeshQuality q = core::evaluate_mesh(r.mesh);
    EXPECT_EQ(q.non_manifold_edges, 0u);
    EXPECT_EQ(q.non_manifold_vertices, 0u);
  }
}

TEST(ThinParts, ANoisyClosedSurfaceLosesItsSliversByDefault) {
  // sphere_20k: a sphere with noise of 5% of its radius. The convection on thin parts leaves
  // small slivers (kept by --open); the default drops them, as --closed does.
  const std::vector<Vec3> points = dataset("sphere_20k.xyz");
  core::ReconstructionOptions o;
  o.thin_parts = core::ThinParts::convect;
  const core::Reconstruction open = core::reconstruct(points, o);
  ASSERT_GT(open.stats.thin_kept, 0u);
  o.thin_parts = core::ThinParts::drop;
  const core::Reconstruction closed = core::reconstruct(points, o);
  o.thin_parts = core::ThinParts::automatic;
  const core::Reconstruction automatic = core::reconstruct(points, o);
  EXPECT_EQ(automatic.stats.thin_kept, 0u);
  EXPECT_EQ(automatic.mesh.triangles, closed.mesh.triangles);
  EXPECT_EQ(evaluate_mesh(automatic.mesh).boundary_edges, 0u);
}

}  // namespace
}  // namespace convect::test
