// stream_file reports every slice (points read, patches written, the active band) as it goes.
#include <gtest/gtest.h>

#include <fstream>

#include "convect/core/mesh_io.hpp"
#include "convect/streaming/file_stream.hpp"
#include "core/io/io_test_support.hpp"
#include "stream_test_support.hpp"

namespace convect::test {
namespace {

TEST(FileStream, ReportsEverySliceWithTheActiveBand) {
  const core::test::TempDir dir;
  const auto points = sorted_along(random_on_torus(3000, 5), Axis::x);
  {
    std::ofstream xyz(dir.file("torus.xyz"));
    xyz.precision(17);
    for (const Vec3& p : points) xyz << p.x << ' ' << p.y << ' ' << p.z << '\n';
  }
  streaming::FileStreamOptions o;
  o.source.input = dir.file("torus.xyz");
  o.source.axis = Axis::x;
  o.source.slice_points = 500;
  o.output = dir.file("out.ply");
  o.stream.evict = true;
  o.stream.max_lag = 2;
  std::vector<std::uint64_t> read, band, patches;
  const streaming::FileStreamStats s = streaming::stream_file(o, {}, [&](const streaming::SliceProgress& p) {
    EXPECT_EQ(p.total_points, points.size());
    EXPECT_EQ(p.engine.slices, read.size() + 1);
    read.push_back(p.points_read);
    band.push_back(p.engine.vertices);
    patches.push_back(p.patches);
  });
  ASSERT_EQ(read.size(), 6u);
  for (std::size_t i = 0; i < read.size(); ++i) {
    EXPECT_EQ(read[i], 500 * (i + 1));
    EXPECT_LE(band[i], read[i]);
    EXPECT_EQ(patches[i], i + 1);  // one patch a slice, written as it arrives
  }
  // The band is narrower than what was read once the bounded regime frees vertices.
  EXPECT_LT(band.back(), read.back());
  EXPECT_EQ(s.patches, read.size() + 1);  // and the one finish() returns
}

TEST(FileStream, AGivenBoxReportsTheHeadersCountAsTheTotal) {
  // No first pass with --bbox: the progress's total is the PLY header's count, none for XYZ.
  const core::test::TempDir dir;
  const auto points = sorted_along(random_on_torus(2000, 7), Axis::x);
  core::write_mesh(dir.file("torus.ply"), {points, {}, {}}, core::MeshFormat::ply_binary);
  core::write_mesh(dir.file("torus.xyz"), {points, {}, {}}, core::MeshFormat::xyz);
  for (const char* name : {"torus.ply", "torus.xyz"}) {
    streaming::FileStreamOptions o;
    o.source.input = dir.file(name);
    o.source.axis = Axis::x;
    o.source.slice_points = 500;
    o.source.bounds = bounding_box(points);
    o.output = dir.file("out.ply");
    std::vector<std::uint64_t> totals;
    streaming::stream_file(o, {}, [&](const streaming::SliceProgress& p) { totals.push_back(p.total_points); });
    ASSERT_EQ(totals.size(), 4u) << name;
    const std::uint64_t expected = std::string(name) == "torus.ply" ? points.size() : 0;
    for (std::uint64_t t : totals) EXPECT_EQ(t, expected) << name;
  }
}

}  // namespace
}  // namespace convect::test
