// The out-of-core sort against std::stable_sort, across several compressed runs; its temporary
// files have no name once open, so none is left in the folder, while sorting or after.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <numeric>

#include "../core/engine/test_points.hpp"
#include "convect/core/error.hpp"
#include "convect/streaming/external_sort.hpp"

namespace convect::test {
namespace {

namespace fs = std::filesystem;

/// A folder of its own under the system temporary folder, removed at the end.
struct Scratch {
  fs::path path = fs::temp_directory_path() / ("convect_sort_test_" + std::to_string(::getpid()));
  Scratch() { fs::create_directories(path); }
  ~Scratch() { fs::remove_all(path); }
  std::string write(const std::string& name, const std::vector<Vec3>& points) const {
    std::ofstream out(path / name);
    out.precision(17);
    for (const Vec3& p : points) out << p.x << ' ' << p.y << ' ' << p.z << '\n';
    return (path / name).string();
  }
  std::size_t entries() const { return static_cast<std::size_t>(std::distance(fs::directory_iterator(path), {})); }
};

/// Reads `sort` to its end in batches of `batch` and checks it hands out `points` in their
/// stable sort along `axis`, each with its position.
void expect_stable_sort(streaming::ExternalSort& sort, const std::vector<Vec3>& points, streaming::Axis axis,
                        std::size_t batch) {
  std::vector<std::uint32_t> order(points.size());
  std::iota(order.begin(), order.end(), 0u);
  std::stable_sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
    return streaming::coordinate(points[a], axis) < streaming::coordinate(points[b], axis);
  });
  std::vector<Vec3> got;
  std::vector<std::uint32_t> positions;
  std::size_t at = 0;
  while (sort.read(got, positions, batch) > 0) {
    ASSERT_LE(got.size(), batch);
    for (std::size_t i = 0; i < got.size(); ++i, ++at) {
      ASSERT_LT(at, points.size());
      ASSERT_EQ(positions[i], order[at]);
      ASSERT_EQ(got[i], points[order[at]]);
    }
  }
  EXPECT_EQ(at, points.size());
}

/// A source handing out `points` in batches of at most `most`; `before_each` runs first.
streaming::PointSource batches_of(const std::vector<Vec3>& points, std::size_t most,
                                  std::function<void()> before_each = {}) {
  auto given = std::make_shared<std::size_t>(0);
  return [&points, most, given, before_each](std::vector<Vec3>& out, std::size_t max) {
    if (before_each) before_each();
    const std::size_t n = std::min({max, most, points.size() - *given});
    out.assign(points.begin() + *given, points.begin() + *given + n);
    *given += n;
    return n;
  };
}

TEST(ExternalSort, MergedRunsEqualTheStableSort) {
  Scratch dir;
  auto points = random_in_cube(6000, 4);
  for (int i = 0; i < 500; ++i) points[i * 11].y = 0.25;  // ties keep file order
  const std::string file = dir.write("in.xyz", points);
  // 1024 records (32 bytes each, two buffers) per run: six runs.
  streaming::ExternalSort sort(file, std::nullopt, streaming::Axis::y, dir.path.string(), 64 * 1024, {});
  EXPECT_EQ(sort.runs(), 6u);
  EXPECT_EQ(dir.entries(), 1u);  // the input: the runs are open but nameless
  expect_stable_sort(sort, points, streaming::Axis::y, 777);
}

TEST(ExternalSort, SortsWhatASourceHandsOut) {
  // The scan simulator's way in: points drawn in batches, never in a file. Their positions are
  // their ranks in the source.
  Scratch dir;
  const auto points = random_in_cube(5000, 9);
  streaming::ExternalSort sort(batches_of(points, 333), streaming::Axis::z, dir.path.string(), 64 * 1024);
  EXPECT_EQ(sort.runs(), 5u);
  EXPECT_EQ(sort.points(), points.size());
  expect_stable_sort(sort, points, streaming::Axis::z, 1000);

  // A source with nothing to give sorts to nothing.
  const std::vector<Vec3> nothing;
  streaming::ExternalSort none(batches_of(nothing, 10), streaming::Axis::z, dir.path.string(), 64 * 1024);
  expect_stable_sort(none, nothing, streaming::Axis::z, 10);
}

TEST(ExternalSort, ManyRunsAreMergedInACascadeWithFewFilesOpen) {
  // 64 KB: runs of 1024 records, merged two at a time as they come (a merge's readers take 512
  // KB each against the other half of the limit): 118 runs, whatever their number only a level's
  // worth of files open, and the result still the stable sort.
  if (!fs::is_directory("/proc/self/fd")) GTEST_SKIP() << "needs /proc to count the open files";
  Scratch dir;
  auto points = random_in_cube(120000, 6);
  for (int i = 0; i < 20000; ++i) points[i * 6].x = 0.5;  // ties keep the order drawn
  std::size_t most_open = 0;
  auto open_files = [] { return static_cast<std::size_t>(std::distance(fs::directory_iterator("/proc/self/fd"), {})); };
  const std::size_t before = open_files();
  streaming::ExternalSort sort(batches_of(points, 1000, [&] { most_open = std::max(most_open, open_files()); }),
                               streaming::Axis::x, dir.path.string(), 64 * 1024);
  EXPECT_EQ(sort.runs(), 118u);
  EXPECT_LE(most_open, before + 8);  // log2(118) levels, one file each
  EXPECT_LE(open_files(), before + 2);  // the final merge: at most two runs
  expect_stable_sort(sort, points, streaming::Axis::x, 4096);
}

TEST(ExternalSort, RunsAreNamelessWhileOpenAndFreedWhenDone) {
  Scratch dir;
  const std::string file = dir.write("in.xyz", random_in_cube(3000, 5));
  std::vector<Vec3> batch;
  std::vector<std::uint32_t> positions;
  {
    streaming::ExternalSort sort(file, std::nullopt, streaming::Axis::z, dir.path.string(), 32 * 1024, {});
    ASSERT_GT(sort.runs(), 1u);
    EXPECT_EQ(dir.entries(), 1u);
    EXPECT_EQ(sort.read(batch, positions, 10000), 3000u);  // read back through the open files
  }
  EXPECT_EQ(dir.entries(), 1u);
}

TEST(ExternalSort, MakesATemporaryFolderThatDoesNotExistYet) {
  Scratch dir;
  const std::string file = dir.write("in.xyz", random_in_cube(3000, 9));
  const fs::path folder = dir.path / "not" / "yet";
  streaming::ExternalSort sort(file, std::nullopt, streaming::Axis::x, folder.string(), 32 * 1024, {});
  EXPECT_GT(sort.runs(), 1u);
  EXPECT_TRUE(fs::is_directory(folder));
  EXPECT_TRUE(fs::is_empty(folder));
}

TEST(ExternalSort, BadInputLeavesNoTemporaryFiles) {
  Scratch dir;
  auto points = random_in_cube(5000, 6);
  const std::string file = dir.write("in.xyz", points);
  std::ofstream(file, std::ios::app) << "1 2 nan\n";
  EXPECT_THROW(streaming::ExternalSort(file, std::nullopt, streaming::Axis::z, dir.path.string(), 32 * 1024, {}),
               core::InputError);
  EXPECT_EQ(dir.entries(), 1u);
}

TEST(ExternalSort, UnwritableTemporaryFolderIsAnOutputError) {
  Scratch dir;
  const std::string file = dir.write("in.xyz", random_in_cube(3000, 8));
  EXPECT_THROW(streaming::ExternalSort(file, std::nullopt, streaming::Axis::z, file + "/below-a-file", 32 * 1024, {}),
               core::OutputError);
  EXPECT_EQ(dir.entries(), 1u);
}

TEST(ExternalSort, SmallInputIsSortedInMemory) {
  Scratch dir;
  const auto points = random_in_cube(100, 7);
  streaming::ExternalSort sort(dir.write("in.xyz", points), std::nullopt, streaming::Axis::x, dir.path.string(),
                               std::uint64_t{1} << 30, {});
  EXPECT_EQ(sort.runs(), 1u);
  std::vector<Vec3> batch;
  std::vector<std::uint32_t> positions;
  EXPECT_EQ(sort.read(batch, positions, 1000), 100u);
  EXPECT_TRUE(std::is_sorted(batch.begin(), batch.end(), [](const Vec3& a, const Vec3& b) { return a.x < b.x; }));
}

}  // namespace
}  // namespace convect::test
