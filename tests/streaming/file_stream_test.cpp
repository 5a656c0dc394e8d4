// stream_file reports every slice (points read, patches written, the active band) as it goes.
#include <gtest/gtest.h>

#include <fstream>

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

}  // namespace
}  // namespace convect::test
