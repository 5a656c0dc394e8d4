// The default thinning (streaming/automatic_spacing.hpp): decided on the first points along the
// axis, the same in memory as in a stream that reads them ahead, and nothing lost by reading ahead.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <memory>
#include <optional>
#include <random>

#include "convect/core/error.hpp"
#include "convect/core/point_reader.hpp"
#include "convect/streaming/automatic_spacing.hpp"
#include "convect/streaming/slice_source.hpp"
#include "core/io/io_test_support.hpp"
#include "stream_test_support.hpp"

namespace convect::streaming {
namespace {

using core::Vec3;
using test::bounding_box;
using test::scan_along_x;

std::string write_xyz(const core::test::TempDir& dir, const std::string& name, const std::vector<Vec3>& points) {
  std::ofstream xyz(dir.file(name));
  xyz.precision(17);
  for (const Vec3& p : points) xyz << p.x << ' ' << p.y << ' ' << p.z << '\n';
  return dir.file(name);
}

/// Options for `scan` as a file sorted along x and given its box, or shuffled (so sorted out of
/// core): 700-point slices, the automatic spacing.
SliceSourceOptions automatic_options(const core::test::TempDir& dir, const std::vector<Vec3>& scan, bool sorted) {
  std::vector<Vec3> points = scan;
  if (!sorted) std::shuffle(points.begin(), points.end(), std::mt19937_64(3));
  SliceSourceOptions o;
  o.input = write_xyz(dir, sorted ? "sorted.xyz" : "shuffled.xyz", points);
  o.axis = Axis::x;
  o.slice_points = 700;
  if (sorted) o.bounds = bounding_box(scan);
  o.automatic_spacing = true;
  return o;
}

/// Every slice's points and ids, in order.
struct Sliced {
  std::vector<Vec3> points;
  std::vector<std::uint32_t> ids;
};
Sliced read_all(SliceSource& source) {
  Sliced out;
  Slice slice;
  while (source.next(slice)) {
    out.points.insert(out.points.end(), slice.points.begin(), slice.points.end());
    out.ids.insert(out.ids.end(), slice.ids.begin(), slice.ids.end());
  }
  return out;
}

TEST(AutomaticSpacing, FirstPointsAlongTheAxisKeepTheTiesOfTheLast) {
  // 30 planes x = 0 .. 29 of 1,500 points each: the 20,000th lowest lies on plane 13, whose
  // points all count (in any order of the input); fewer points than that: all of them.
  std::vector<Vec3> points;
  std::mt19937_64 random(5);
  std::uniform_real_distribution<double> unit(0, 1);
  for (int plane = 0; plane < 30; ++plane)
    for (int k = 0; k < 1500; ++k) points.push_back({double(plane), unit(random), unit(random)});
  std::shuffle(points.begin(), points.end(), random);
  const std::vector<Vec3> first = first_along(points, Axis::x);
  EXPECT_EQ(first.size(), 21000u);
  EXPECT_TRUE(std::all_of(first.begin(), first.end(), [](const Vec3& p) { return p.x <= 13; }));
  EXPECT_EQ(first_along(points, Axis::y).size(), kAutomaticSpacingSamples);
  points.resize(12000);
  EXPECT_EQ(first_along(points, Axis::x).size(), 12000u);
}

TEST(AutomaticSpacing, AStreamDecidesAsInMemoryAndLosesNothingReadAhead) {
  // A triceratops scan of 30,000 points (and the mesh's vertices) with noise of 0.4% of the diagonal (thick at this
  // density), sorted and given its box (the file read as it is), and shuffled (sorted out of
  // core): the spacing decided on the first points equals the one decided in memory, and the
  // slices are those of that spacing given.
  core::test::TempDir dir;
  const std::vector<Vec3> scan = scan_along_x("triceratops.off", 30000, 7, 0.004);
  // With denoising off (--denoise 0) the noise, about half the spacing, is thinned.
  const AutomaticSpacing in_memory = automatic_spacing(noise_of_first(first_along(scan, Axis::x)), false);
  ASSERT_GT(in_memory.spacing, 0);
  EXPECT_EQ(in_memory.denoise, 0);
  for (bool sorted : {true, false}) {
    SliceSourceOptions o = automatic_options(dir, scan, sorted);
    {  // by default the same noise is denoised, as in memory, and nothing is thinned
      SliceSource denoised(o, {});
      EXPECT_EQ(denoised.denoise_neighbours(), automatic_spacing(in_memory.estimate, true).denoise);
      EXPECT_EQ(denoised.denoise_neighbours(), kDefaultDenoiseNeighbours);
      EXPECT_EQ(denoised.min_spacing(), 0);
    }
    o.denoise_neighbours = 0;
    SliceSource decided(o, {});
    ASSERT_TRUE(decided.spacing_decision());
    EXPECT_EQ(decided.spacing_decision()->spacing, in_memory.spacing) << sorted;
    EXPECT_EQ(decided.min_spacing(), in_memory.spacing);
    EXPECT_EQ(decided.spacing_decision()->estimate.deviation, in_memory.estimate.deviation);
    o.automatic_spacing = false;
    o.min_spacing = in_memory.spacing;
    SliceSource given(o, {});
    const Sliced a = read_all(decided), b = read_all(given);
    EXPECT_EQ(a.points, b.points) << sorted;
    EXPECT_EQ(a.ids, b.ids) << sorted;
    EXPECT_EQ(decided.points_dropped(), given.points_dropped());
    EXPECT_GT(decided.points_dropped(), 3000u);
    EXPECT_EQ(decided.points_read(), scan.size());
  }
}

TEST(AutomaticSpacing, PointsAlreadyReadSliceAsTheirFileDoes) {
  // An in-core run that read the file and then decided to denoise or thin hands the source its
  // points: the slices, ids, decisions and counts are those of the file read again, sorted or
  // shuffled (sorted in memory), with or without a box given.
  core::test::TempDir dir;
  const std::vector<Vec3> scan = scan_along_x("triceratops.off", 30000, 7, 0.004);
  for (bool sorted : {true, false}) {
    for (std::optional<int> denoise : {std::optional<int>(), std::optional<int>(0)}) {
      SliceSourceOptions o = automatic_options(dir, scan, sorted);
      o.denoise_neighbours = denoise;
      SliceSource from_file(o, {});
      SliceSource from_memory(
          o, std::make_shared<const std::vector<Vec3>>(core::read_all_points(o.input).points), {});
      EXPECT_EQ(from_memory.denoise_neighbours(), from_file.denoise_neighbours());
      EXPECT_EQ(from_memory.denoise_neighbours(), denoise ? 0 : kDefaultDenoiseNeighbours);
      EXPECT_EQ(from_memory.min_spacing(), from_file.min_spacing());
      EXPECT_EQ(from_memory.total_points(), scan.size());
      EXPECT_EQ(from_memory.sorted_runs(), from_file.sorted_runs());
      EXPECT_EQ(from_memory.bounds().min, from_file.bounds().min);
      EXPECT_EQ(from_memory.bounds().max, from_file.bounds().max);
      const Sliced a = read_all(from_file), b = read_all(from_memory);
      EXPECT_EQ(a.points.size(), scan.size() - from_file.points_dropped());
      EXPECT_EQ(b.points, a.points) << sorted;
      EXPECT_EQ(b.ids, a.ids) << sorted;
      EXPECT_EQ(from_memory.points_dropped(), from_file.points_dropped());
    }
  }
}

TEST(AutomaticSpacing, ThinNoiseKeepsEveryPoint) {
  core::test::TempDir dir;
  const std::vector<Vec3> scan = scan_along_x("triceratops.off", 30000, 7);
  SliceSourceOptions o;
  o.input = write_xyz(dir, "scan.xyz", scan);
  o.axis = Axis::x;
  o.slice_points = 700;
  o.automatic_spacing = true;
  SliceSource source(o, {});
  ASSERT_TRUE(source.spacing_decision());
  EXPECT_EQ(source.min_spacing(), 0);
  EXPECT_LT(source.spacing_decision()->estimate.deviation, 0.1 * source.spacing_decision()->estimate.spacing);
  EXPECT_EQ(read_all(source).points, scan);
  EXPECT_EQ(source.points_dropped(), 0u);
}

TEST(AutomaticSpacing, DenoisesFromATenthToThreeQuartersOfTheSpacing) {
  auto decide = [](double deviation, bool may_denoise) {
    return automatic_spacing(core::NoiseEstimate{deviation, 1.0, 1000}, may_denoise);
  };
  EXPECT_EQ(decide(0.05, true).denoise, 0);
  EXPECT_EQ(decide(0.05, true).spacing, 0);
  EXPECT_EQ(decide(0.15, true).denoise, kDefaultDenoiseNeighbours);
  EXPECT_EQ(decide(0.6, true).denoise, kDefaultDenoiseNeighbours);
  EXPECT_EQ(decide(0.6, true).spacing, 0);
  EXPECT_EQ(decide(0.8, true).denoise, 0);
  EXPECT_EQ(decide(0.8, true).spacing, 1.6);
  EXPECT_EQ(decide(0.3, false).spacing, 0);
  EXPECT_EQ(decide(0.6, false).denoise, 0);
  EXPECT_EQ(decide(0.6, false).spacing, 1.2);
  EXPECT_EQ(automatic_spacing(core::NoiseEstimate{}, true).denoise, 0);  // nothing measured
}

TEST(AutomaticSpacing, DenoisedSlicesKeepTheirPromisesInTheGrownBox) {
  // A noisy scan given its box, denoised: the box grows by the planes' radius and holds every
  // point sent; no point lies below a bound an earlier slice promised; every point goes out once,
  // moved, with its position as id; the slicing changes none of that, and nothing is thinned.
  core::test::TempDir dir;
  const std::vector<Vec3> scan = scan_along_x("triceratops.off", 30000, 7, 0.004);
  std::vector<std::vector<std::pair<std::uint32_t, Vec3>>> runs;
  for (std::uint64_t slice_points : {700u, 50000u}) {
    SliceSourceOptions o;
    o.input = write_xyz(dir, "sorted.xyz", scan);
    o.axis = Axis::x;
    o.slice_points = slice_points;
    o.bounds = bounding_box(scan);
    o.automatic_spacing = true;
    o.denoise_neighbours = 24;
    SliceSource source(o, {});
    ASSERT_TRUE(source.spacing_decision());
    EXPECT_EQ(source.min_spacing(), 0);
    const double r = source.denoise_radius();
    EXPECT_EQ(r, kDenoiseRadiusSpacings * source.spacing_decision()->estimate.spacing);
    const Box& b = source.bounds();
    EXPECT_EQ(b.min.x, o.bounds->min.x - r);
    EXPECT_EQ(b.max.z, o.bounds->max.z + r);
    std::vector<std::pair<std::uint32_t, Vec3>> sent;
    double promised = -INFINITY;
    std::size_t moved = 0;
    Slice slice;
    while (source.next(slice)) {
      ASSERT_EQ(slice.ids.size(), slice.points.size());
      for (std::size_t i = 0; i < slice.points.size(); ++i) {
        const Vec3& p = slice.points[i];
        EXPECT_GE(p.x, promised);
        EXPECT_TRUE(p.x >= b.min.x && p.y >= b.min.y && p.z >= b.min.z && p.x <= b.max.x && p.y <= b.max.y &&
                    p.z <= b.max.z);
        ASSERT_LT(slice.ids[i], scan.size());
        moved += !(p == scan[slice.ids[i]]);
        sent.emplace_back(slice.ids[i], p);
      }
      promised = slice.next_lower_bound;
    }
    EXPECT_GT(moved, scan.size() * 9 / 10);
    std::sort(sent.begin(), sent.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
    ASSERT_EQ(sent.size(), scan.size());
    for (std::size_t i = 0; i < sent.size(); ++i) ASSERT_EQ(sent[i].first, i);
    runs.push_back(std::move(sent));
  }
  EXPECT_EQ(runs[0], runs[1]);
}

TEST(AutomaticSpacing, ADenoisedPointOutsideTheGivenBoxIsAnError) {
  // The engine checks the grown box; a point outside the box given is caught before the
  // projection could move it in, and named.
  core::test::TempDir dir;
  std::vector<Vec3> scan = scan_along_x("triceratops.off", 30000, 7, 0.004);
  SliceSourceOptions o;
  o.axis = Axis::x;
  o.bounds = bounding_box(scan);
  scan[20000].y = o.bounds->max.y + 1e-6;
  o.input = write_xyz(dir, "sorted.xyz", scan);
  o.denoise_neighbours = 24;
  SliceSource source(o, {});
  ASSERT_GT(source.denoise_radius(), 1e-3);
  try {
    read_all(source);
    FAIL() << "no error";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("point 20000"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("outside the given bounding box"), std::string::npos) << e.what();
  }
}

TEST(AutomaticSpacing, ASpacingBothGivenAndAutomaticIsRefused) {
  core::test::TempDir dir;
  SliceSourceOptions o;
  o.input = write_xyz(dir, "scan.xyz", scan_along_x("triceratops.off", 100, 7));
  o.automatic_spacing = true;
  o.min_spacing = 0.1;
  EXPECT_THROW(SliceSource(o, {}), core::InvalidInput);
}

}  // namespace
}  // namespace convect::streaming
