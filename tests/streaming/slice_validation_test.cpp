// Bad slices are refused with an error naming the point, and the stream stays usable: the result
// is as if the bad slice had never been sent.
#include <gtest/gtest.h>

#include <cmath>

#include "../core/engine/test_points.hpp"
#include "convect/core/reconstruct.hpp"
#include "convect/streaming/stream_engine.hpp"

namespace convect::test {
namespace {

streaming::StreamOptions unit_box_options() {
  streaming::StreamOptions o;
  o.bounds = {{-1, -1, -1}, {1, 1, 1}};
  o.axis = streaming::Axis::z;
  o.mode = core::SurfaceMode::raw;
  o.max_lag = 0;  // exact: the streamed result is compared with the in-core one
  return o;
}

std::string error_of(streaming::StreamEngine& e, const std::vector<Vec3>& slice, double bound) {
  try {
    e.add_slice(slice, bound);
  } catch (const streaming::SliceError& err) {
    return err.what();
  }
  return "";
}

TEST(SliceValidation, BadPointsAreNamedAndTheStreamGoesOn) {
  auto points = random_in_cube(300, 2);
  std::sort(points.begin(), points.end(), [](const Vec3& a, const Vec3& b) { return a.z < b.z; });
  const std::vector<Vec3> first(points.begin(), points.begin() + 150), second(points.begin() + 150, points.end());
  streaming::StreamEngine e(unit_box_options());
  std::size_t triangles = e.add_slice(first, second.front().z).triangles.size();

  EXPECT_NE(error_of(e, {second[0], {0.1, NAN, 0.9}}, 0.95).find("slice 1: point 1 (id 151) has a non-finite"),
            std::string::npos);
  EXPECT_NE(error_of(e, {{0.5, 0.5, 1.5}}, 0.95).find("point 0 (id 150) (0.5, 0.5, 1.5) lies outside the bounding box"),
            std::string::npos);
  EXPECT_NE(error_of(e, {{0.5, 0.5, first.front().z}}, 0.95).find("lies below the bound"), std::string::npos);
  EXPECT_NE(error_of(e, {}, first.front().z).find("next_lower_bound"), std::string::npos);
  EXPECT_NE(error_of(e, {}, NAN).find("not finite"), std::string::npos);
  EXPECT_EQ(e.stats().slices, 1u);
  EXPECT_EQ(e.stats().points, 150u);

  triangles += e.add_slice({}, second.front().z).triangles.size();  // an empty slice is legal
  triangles += e.add_slice(second, 1.0).triangles.size();
  triangles += e.finish().triangles.size();
  core::ReconstructionOptions o;
  o.mode = core::SurfaceMode::raw;
  EXPECT_EQ(triangles, core::reconstruct(points, o).mesh.triangles.size());
}

TEST(SliceValidation, NothingFollowsFinish) {
  streaming::StreamEngine e(unit_box_options());
  e.add_slice(random_in_cube(20, 1), 1.0);
  e.finish();
  EXPECT_THROW(e.add_slice({}, 1.0), streaming::SliceError);
  EXPECT_THROW(e.finish(), streaming::SliceError);
}

TEST(SliceValidation, TooFewPointsFailAtFinish) {
  streaming::StreamEngine e(unit_box_options());
  e.add_slice({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, 0.5);
  EXPECT_THROW(e.finish(), core::InvalidInput);
}

TEST(SliceValidation, BadBoxIsRefusedAtOpening) {
  streaming::StreamOptions o = unit_box_options();
  o.bounds.min.x = 2;
  EXPECT_THROW(streaming::StreamEngine{o}, core::InvalidInput);
  o = unit_box_options();
  o.bounds.max.y = INFINITY;
  EXPECT_THROW(streaming::StreamEngine{o}, core::InvalidInput);
}

}  // namespace
}  // namespace convect::test
