// reconstruct(feed): the points given a batch at a time from another thread, in any order, give
// the reconstruction of the vector of them in input order; the feed's errors come back.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <stdexcept>

#include "convect/core/error.hpp"
#include "convect/core/reconstruct.hpp"
#include "test_points.hpp"

namespace convect::test {
namespace {

/// Gives points[i] at position i, in batches of random sizes and a shuffled order; throws
/// `error` instead of the batch after `fail_after` batches (when set).
class ShuffledFeed : public core::PointFeed {
 public:
  ShuffledFeed(const std::vector<Vec3>& points, unsigned seed, int fail_after = -1)
      : points_(points), order_(points.size()), random_(seed), fail_after_(fail_after) {
    std::iota(order_.begin(), order_.end(), 0u);
    std::shuffle(order_.begin(), order_.end(), random_);
  }
  bool next(std::vector<Vec3>& points, std::vector<std::uint32_t>& positions) override {
    if (batches_ == fail_after_) throw std::runtime_error("the feed broke");
    if (given_ == order_.size()) return false;
    const std::size_t size = std::min<std::size_t>(order_.size() - given_, 1 + random_() % 700);
    points.clear();
    positions.clear();
    for (std::size_t n = given_; n < given_ + size; ++n) {
      positions.push_back(order_[n]);
      points.push_back(points_[order_[n]]);
    }
    given_ += size;
    ++batches_;
    return true;
  }
  std::uint64_t expected_points() const override { return points_.size(); }

 private:
  const std::vector<Vec3>& points_;
  std::vector<std::uint32_t> order_;
  std::mt19937 random_;
  int fail_after_;
  std::size_t given_ = 0;
  int batches_ = 0;
};

/// The mesh's triangles by their corners' coordinates, each from its smallest corner, sorted.
std::vector<std::array<Vec3, 3>> by_coordinates(const core::Mesh& m) {
  auto less = [](const Vec3& a, const Vec3& b) { return std::tie(a.x, a.y, a.z) < std::tie(b.x, b.y, b.z); };
  std::vector<std::array<Vec3, 3>> out;
  for (const core::Triangle& t : m.triangles) {
    std::array<Vec3, 3> c{m.vertices[t[0]], m.vertices[t[1]], m.vertices[t[2]]};
    std::rotate(c.begin(), std::min_element(c.begin(), c.end(), less), c.end());
    out.push_back(c);
  }
  std::sort(out.begin(), out.end(), [&](const auto& a, const auto& b) {
    return std::lexicographical_compare(a.begin(), a.end(), b.begin(), b.end(), less);
  });
  return out;
}

std::string error_of(core::PointFeed& feed) {
  try {
    core::reconstruct(feed, {});
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

TEST(PointFeed, AShuffledFeedGivesTheReconstructionOfThePointsInInputOrder) {
  std::vector<Vec3> points = random_on_torus(6000, 11);
  for (std::size_t i = 0; i < 40; ++i) points.push_back(points[97 * i]);  // duplicates, merged
  const core::Reconstruction whole = core::reconstruct(points, {});
  ASSERT_GT(whole.mesh.triangles.size(), 10000u);
  for (unsigned seed : {1u, 2u}) {
    ShuffledFeed feed(points, seed);
    std::vector<core::Progress> heard;
    core::ReconstructionOptions options;
    options.progress = [&](const core::Progress& p) { heard.push_back(p); };
    const core::Reconstruction fed = core::reconstruct(feed, options);
    EXPECT_EQ(by_coordinates(fed.mesh), by_coordinates(whole.mesh));
    EXPECT_EQ(fed.stats.input_points, points.size());
    EXPECT_EQ(fed.stats.duplicates_merged, 40u);
    EXPECT_EQ(fed.stats.vertices, whole.stats.vertices);
    EXPECT_EQ(fed.stats.swept_cells, whole.stats.swept_cells);
    // Output vertices are the points used, in input order, then the split's copies, as whole's.
    EXPECT_EQ(fed.input_index, whole.input_index);
    for (std::size_t v = 0; v < fed.mesh.vertices.size(); ++v) ASSERT_EQ(fed.mesh.vertices[v], points[fed.input_index[v]]);
    // The triangulation's progress counts up to every point.
    ASSERT_FALSE(heard.empty());
    EXPECT_EQ(std::string(heard.front().stage), "delaunay");
    const auto last_delaunay = std::find_if(heard.rbegin(), heard.rend(),
                                            [](const core::Progress& p) { return std::string(p.stage) == "delaunay"; });
    EXPECT_EQ(last_delaunay->done, points.size());
    EXPECT_EQ(last_delaunay->total, points.size());
  }
}

TEST(PointFeed, TheFeedsErrorComesBack) {
  const std::vector<Vec3> points = random_on_torus(20000, 3);
  ShuffledFeed failing(points, 5, 7);
  EXPECT_EQ(error_of(failing), "the feed broke");
  ShuffledFeed at_once(points, 5, 0);
  EXPECT_EQ(error_of(at_once), "the feed broke");
}

TEST(PointFeed, ANonFiniteCoordinateIsNamedByItsInputPosition) {
  std::vector<Vec3> points = random_on_torus(3000, 4);
  points[1234].y = std::nan("");
  ShuffledFeed feed(points, 6);
  EXPECT_EQ(error_of(feed), "point 1234 has a non-finite coordinate");
}

/// Gives two batches with the same position.
class RepeatingFeed : public core::PointFeed {
 public:
  bool next(std::vector<Vec3>& points, std::vector<std::uint32_t>& positions) override {
    if (batches_++ == 2) return false;
    points = random_in_cube(10, batches_);
    positions.resize(10);
    std::iota(positions.begin(), positions.end(), 5u);
    return true;
  }

 private:
  unsigned batches_ = 0;
};

TEST(PointFeed, APositionGivenTwiceIsRefused) {
  RepeatingFeed feed;
  EXPECT_NE(error_of(feed).find("input position 5 twice"), std::string::npos);
}

TEST(PointFeed, AnEmptyFeedHasTooFewPoints) {
  const std::vector<Vec3> none;
  ShuffledFeed feed(none, 1);
  EXPECT_NE(error_of(feed).find("fewer than 4 affinely independent points"), std::string::npos);
}

}  // namespace
}  // namespace convect::test
