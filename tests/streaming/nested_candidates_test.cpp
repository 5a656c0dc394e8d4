// NestedCandidates: the test of core::nested_points (an unreached sample goes on to the next pass
// when most of its k nearest samples are unreached too), made as the statuses become final and
// while neighbours leave the triangulation. Checked against brute-force nearest neighbours.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>

#include "../core/engine/test_points.hpp"
#include "nested_candidates.hpp"
#include "convect/core/delaunay_insertion.hpp"

namespace convect::test {
namespace {

using streaming::NestedCandidates;
using Status = NestedCandidates::Status;

constexpr int kK = 4;

/// The definition: an unreached sample goes on when more than half its k nearest are unreached.
bool goes_on(const std::vector<Vec3>& points, std::uint32_t id, const std::function<Status(std::uint32_t)>& status) {
  std::vector<std::pair<double, std::uint32_t>> by_distance;
  for (std::uint32_t j = 0; j < points.size(); ++j)
    if (j != id) by_distance.emplace_back(core::norm(core::sub(points[j], points[id])), j);
  std::sort(by_distance.begin(), by_distance.end());
  int unreached = 0;
  for (int i = 0; i < kK; ++i) unreached += status(by_distance[i].second) == Status::unreached;
  return 2 * unreached > kK;
}

struct Fixture {
  std::vector<Vec3> points = random_in_cube(600, 17);
  core::Delaunay dt;
  streaming::FutureRegion future{{{-1, -1, -1}, {2, 2, 2}}, streaming::Axis::z};
  NestedCandidates candidates{dt, kK, future};
  std::vector<core::Vertex_handle> waiting;
  /// Every third sample unreached, the rest reached: a mix where both answers occur.
  static Status status_of(std::uint32_t id) { return id % 3 == 0 ? Status::unreached : Status::reached; }

  Fixture() {
    core::insert_points(dt, points, nullptr, 0, nullptr, {});
    for (auto v = dt.finite_vertices_begin(); v != dt.finite_vertices_end(); ++v)
      if (v->info().id % 3 == 0 && v->info().id % 2 == 0) waiting.push_back(v);
    for (core::Vertex_handle v : waiting) candidates.add(v);
  }
  std::map<std::uint32_t, bool> decide(const NestedCandidates::StatusOf& status) {
    std::map<std::uint32_t, bool> out;
    candidates.decide(status, [&](core::Vertex_handle v, bool on) { out[v->info().id] = on; });
    return out;
  }
};

TEST(NestedCandidates, DecideAsTheDefinitionWhileNeighboursLeave) {
  Fixture f;
  auto status = [](core::Vertex_handle v) { return Fixture::status_of(v->info().id); };
  // Half the samples that do not wait leave, in two rounds, keeping what the waiting ones need.
  for (int round = 0; round < 2; ++round) {
    std::vector<core::Vertex_handle> going;
    for (auto v = f.dt.finite_vertices_begin(); v != f.dt.finite_vertices_end(); ++v)
      if (v->info().id % 2 == 1 && v->info().id % 4 == std::uint32_t(2 * round + 1)) going.push_back(v);
    ASSERT_GT(going.size(), 50u);
    for (core::Vertex_handle v : going) v->info().flags = 1;
    f.candidates.keep_leaving_neighbours([](core::Vertex_handle v) { return v->info().flags == 1; }, status);
    for (core::Vertex_handle v : going) f.dt.remove(v);
  }
  f.future.close();
  const std::map<std::uint32_t, bool> got = f.decide(status);
  ASSERT_EQ(got.size(), f.waiting.size());
  EXPECT_TRUE(f.candidates.waiting().empty());
  std::size_t on = 0;
  for (const auto& [id, nested] : got) {
    EXPECT_EQ(nested, goes_on(f.points, id, Fixture::status_of)) << "sample " << id;
    on += nested;
  }
  EXPECT_GT(on, 0u);
  EXPECT_LT(on, got.size());
}

TEST(NestedCandidates, WaitWhileANeighbourOrALaterPointMayChange) {
  Fixture f;
  // Later points come at z >= 0.5: a sample is decided once none can come closer than its k-th
  // nearest, so those decided lie below 0.5 and those near 0.5 wait.
  f.future.raise(0.5);
  const std::map<std::uint32_t, bool> below = f.decide([](core::Vertex_handle v) { return Fixture::status_of(v->info().id); });
  EXPECT_GT(below.size(), 0u);
  for (const auto& [id, nested] : below) EXPECT_LT(f.points[id].z, 0.5) << "sample " << id;
  EXPECT_TRUE(std::any_of(f.candidates.waiting().begin(), f.candidates.waiting().end(),
                          [](core::Vertex_handle v) { return v->point().z() < 0.5; }));
  // No later point, but samples whose status is not final yet: those near them wait.
  f.future.close();
  auto partly_known = [](core::Vertex_handle v) {
    return v->info().id % 5 == 0 ? Status::unknown : Fixture::status_of(v->info().id);
  };
  const std::map<std::uint32_t, bool> first = f.decide(partly_known);
  EXPECT_GT(first.size(), 0u);
  EXPECT_GT(f.candidates.waiting().size(), 0u);
  for (core::Vertex_handle v : f.candidates.waiting()) EXPECT_EQ(first.count(v->info().id), 0u);
  const std::map<std::uint32_t, bool> rest = f.decide([](core::Vertex_handle v) { return Fixture::status_of(v->info().id); });
  EXPECT_EQ(below.size() + first.size() + rest.size(), f.waiting.size());
}

}  // namespace
}  // namespace convect::test
