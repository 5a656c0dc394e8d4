// Point reading of XYZ, OFF and OBJ files, format detection, batching and the real datasets.
#include "convect/core/point_reader.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <vector>

#include "convect/core/error.hpp"
#include "io_test_support.hpp"

namespace convect::core {
namespace {

using test::error_is;
using test::input_error;
using test::read_in_batches;
using test::TempDir;

const std::vector<Vec3> kThree = {{1, 2, 3}, {-4.5, 0.25, 1e-3}, {7, 8, 9}};

// ---- XYZ ----

TEST(XyzReader, ReadsThreeColumns) {
  TempDir dir;
  const auto path = dir.write("p.xyz", "1 2 3\n-4.5 0.25 1e-3\n7 8 9\n");
  const PointBatch batch = read_all_points(path);
  EXPECT_EQ(batch.points, kThree);
  EXPECT_TRUE(batch.normals.empty());
}

TEST(XyzReader, ReadsSixColumnsAsNormals) {
  TempDir dir;
  const auto path = dir.write("p.xyz", "1 2 3 0 0 1\n4 5 6 0 1 0\n");
  auto reader = open_point_reader(path);
  EXPECT_TRUE(reader->has_normals());
  const PointBatch batch = read_all_points(path);
  EXPECT_EQ(batch.points, (std::vector<Vec3>{{1, 2, 3}, {4, 5, 6}}));
  EXPECT_EQ(batch.normals, (std::vector<Vec3>{{0, 0, 1}, {0, 1, 0}}));
}

TEST(XyzReader, SkipsBlankAndCommentLines) {
  TempDir dir;
  const auto path = dir.write("p.xyz", "# header\n\n1 2 3\n   \n  # indented comment\n-4.5 0.25 1e-3\n7 8 9");
  EXPECT_EQ(read_all_points(path).points, kThree);
}

TEST(XyzReader, AcceptsTabsCrlfAndPlusSigns) {
  TempDir dir;
  const auto path = dir.write("p.xyz", "1\t2\t3\r\n-4.5  0.25 +1e-3\r\n+7 8 9\r\n");
  EXPECT_EQ(read_all_points(path).points, kThree);
}

TEST(XyzReader, ParsesDoublesExactly) {
  TempDir dir;
  const auto path = dir.write("p.xyz", "0.1 0.30000000000000004 1.7976931348623157e308\n");
  const Vec3 p = read_all_points(path).points.at(0);
  EXPECT_EQ(p.x, 0.1);
  EXPECT_EQ(p.y, 0.1 + 0.2);
  EXPECT_EQ(p.z, 1.7976931348623157e308);
}

TEST(XyzReader, HasNoDeclaredCount) {
  TempDir dir;
  EXPECT_FALSE(open_point_reader(dir.write("p.xyz", "1 2 3\n"))->declared_count());
}

TEST(XyzReader, RejectsWrongColumnCountOnFirstLine) {
  TempDir dir;
  const auto path = dir.write("p.xyz", "# c\n1 2 3 4\n");
  EXPECT_TRUE(error_is(input_error([&] { read_all_points(path); }), path, "line 2", "expected 3 or 6 values"));
}

TEST(XyzReader, RejectsColumnCountChange) {
  TempDir dir;
  const auto path = dir.write("p.xyz", "1 2 3\n4 5 6\n7 8 9 1\n");
  EXPECT_TRUE(
      error_is(input_error([&] { read_all_points(path); }), path, "line 3", "expected 3 values as on line 1, found 4"));
}

TEST(XyzReader, RejectsNonNumericTokenQuoted) {
  TempDir dir;
  const auto path = dir.write("p.xyz", "1 2 3\n4 abc 6\n");
  EXPECT_TRUE(error_is(input_error([&] { read_all_points(path); }), path, "line 2", "not a number: 'abc'"));
}

TEST(XyzReader, RejectsTruncatedNumberAtEndOfFile) {
  TempDir dir;
  const auto path = dir.write("p.xyz", "1 2 3\n4 5 6e");
  EXPECT_TRUE(error_is(input_error([&] { read_all_points(path); }), path, "line 2", "not a number: '6e'"));
}

TEST(XyzReader, RejectsNanCoordinate) {
  TempDir dir;
  const auto path = dir.write("p.xyz", "1 2 3\n4 nan 6\n");
  EXPECT_TRUE(
      error_is(input_error([&] { read_all_points(path); }), path, "line 2", "NaN or infinite coordinate: 'nan'"));
}

TEST(XyzReader, RejectsInfiniteAndOverflowingCoordinates) {
  TempDir dir;
  const auto inf = dir.write("a.xyz", "1 2 -inf\n");
  EXPECT_TRUE(error_is(input_error([&] { read_all_points(inf); }), inf, "line 1", "NaN or infinite coordinate"));
  const auto huge = dir.write("b.xyz", "1 2 3\n1e999 2 3\n");
  EXPECT_TRUE(error_is(input_error([&] { read_all_points(huge); }), huge, "line 2", "'1e999'"));
}

TEST(XyzReader, AcceptsUnderflowingCoordinateAsTiny) {
  TempDir dir;
  const Vec3 p = read_all_points(dir.write("p.xyz", "1e-400 2 3\n")).points.at(0);
  EXPECT_EQ(p.x, 0.0);
  EXPECT_EQ(p.y, 2.0);
}

TEST(XyzReader, RejectsNanNormal) {
  TempDir dir;
  const auto path = dir.write("p.xyz", "1 2 3 0 0 1\n1 2 3 0 nan 1\n");
  EXPECT_TRUE(error_is(input_error([&] { read_all_points(path); }), path, "line 2", "NaN or infinite normal"));
}

TEST(XyzReader, FileOfOnlyCommentsHasNoPoints) {
  TempDir dir;
  const auto path = dir.write("p.xyz", "# nothing\n# here\n\n");
  PointBatch batch;
  EXPECT_EQ(open_point_reader(path)->read(batch, 10), 0u);
  EXPECT_TRUE(error_is(input_error([&] { read_all_points(path); }), path, "", "no points"));
}

TEST(XyzReader, ReportsBytesReadAndFileSize) {
  TempDir dir;
  const std::string text = "1 2 3\n4 5 6\n";
  auto reader = open_point_reader(dir.write("p.xyz", text));
  EXPECT_EQ(reader->file_size(), text.size());
  PointBatch batch;
  while (reader->read(batch, 1) > 0) {
  }
  EXPECT_EQ(reader->bytes_read(), text.size());
}

TEST(XyzReader, ReadsGarbageWithoutCrashing) {
  TempDir dir;
  std::string garbage;
  for (int i = 0; i < 5000; ++i) garbage += static_cast<char>((i * 7919) % 256);
  const auto path = dir.write("g.xyz", garbage);
  EXPECT_FALSE(input_error([&] { read_all_points(path); }).empty());
}

// ---- OFF ----

TEST(OffReader, ReadsDeclaredVerticesAndSkipsFaces) {
  TempDir dir;
  const auto path =
      dir.write("m.off", "OFF\n# comment\n3 1 0\n\n1 2 3\n-4.5 0.25 1e-3 # trailing comment\n7 8 9\n3 0 1 2\n");
  auto reader = open_point_reader(path);
  EXPECT_EQ(reader->declared_count(), 3u);
  EXPECT_FALSE(reader->has_normals());
  EXPECT_EQ(read_all_points(path).points, kThree);
}

TEST(OffReader, RejectsBadOrMissingFacesAfterTheVertices) {
  // Read for points, the file must still hold the faces it declares, well formed.
  TempDir dir;
  const std::string vertices = "OFF\n3 2 0\n1 2 3\n4 5 6\n7 8 9\n3 0 1 2\n";
  const auto out_of_range = dir.write("a.off", vertices + "3 0 1 99999\n");
  EXPECT_TRUE(error_is(input_error([&] { read_all_points(out_of_range); }), out_of_range, "line 7",
                       "face 1: vertex index 99999 out of range (3 vertices)"));
  const auto garbled = dir.write("b.off", vertices + "abc\n");
  EXPECT_TRUE(error_is(input_error([&] { read_all_points(garbled); }), garbled, "line 7", "face size"));
  const auto cut = dir.write("c.off", vertices);
  EXPECT_TRUE(error_is(input_error([&] { read_all_points(cut); }), cut, "", "truncated: expected 2 faces, file ends after 1"));
}

TEST(OffReader, AcceptsCountsOnTheHeaderLine) {
  TempDir dir;
  const auto path = dir.write("m.off", "OFF 3 0 0\n1 2 3\n-4.5 0.25 1e-3\n7 8 9\n");
  EXPECT_EQ(read_all_points(path).points, kThree);
}

TEST(OffReader, ReadsNoffNormals) {
  TempDir dir;
  const auto path = dir.write("m.off", "NOFF\n2 0 0\n1 2 3 0 0 1\n4 5 6 1 0 0\n");
  auto reader = open_point_reader(path);
  EXPECT_TRUE(reader->has_normals());
  const PointBatch batch = read_all_points(path);
  EXPECT_EQ(batch.points, (std::vector<Vec3>{{1, 2, 3}, {4, 5, 6}}));
  EXPECT_EQ(batch.normals, (std::vector<Vec3>{{0, 0, 1}, {1, 0, 0}}));
}

TEST(OffReader, RejectsFewerVertexLinesThanDeclared) {
  TempDir dir;
  const auto path = dir.write("m.off", "OFF\n3 0 0\n1 2 3\n4 5 6\n");
  EXPECT_TRUE(error_is(input_error([&] { read_all_points(path); }), path, "line 5",
                       "truncated: expected 3 vertices, file ends after 2"));
}

TEST(OffReader, RejectsFaceLineWhereVertexIsDeclared) {
  TempDir dir;
  const auto path = dir.write("m.off", "OFF\n3 1 0\n1 2 3\n4 5 6\n3 0 1 2\n");
  EXPECT_TRUE(error_is(input_error([&] { read_all_points(path); }), path, "line 5",
                       "too many values for vertex 2: expected 3, found 4"));
}

TEST(OffReader, RejectsTooFewValues) {
  TempDir dir;
  const auto path = dir.write("m.off", "OFF\n2 0 0\n1 2 3\n4 5\n");
  EXPECT_TRUE(error_is(input_error([&] { read_all_points(path); }), path, "line 4",
                       "too few values for vertex 1: expected 3, found 2"));
}

TEST(OffReader, RejectsMissingKeyword) {
  TempDir dir;
  const auto path = dir.write("m.off", "3 0 0\n1 2 3\n");
  EXPECT_TRUE(error_is(input_error([&] { read_all_points(path); }), path, "line 1", "not an OFF file"));
}

TEST(OffReader, RejectsUnsupportedVariant) {
  TempDir dir;
  const auto path = dir.write("m.off", "COFF\n1 0 0\n1 2 3 255 0 0 255\n");
  EXPECT_TRUE(error_is(input_error([&] { read_all_points(path); }), path, "line 1", "unsupported OFF variant 'COFF'"));
}

TEST(OffReader, RejectsBadCounts) {
  TempDir dir;
  const auto path = dir.write("m.off", "OFF\n3 x 0\n");
  EXPECT_TRUE(error_is(input_error([&] { open_point_reader(path); }), path, "line 2", "bad face count: 'x'"));
  const auto negative = dir.write("n.off", "OFF\n-3 0 0\n");
  EXPECT_TRUE(error_is(input_error([&] { open_point_reader(negative); }), negative, "line 2", "bad vertex count"));
}

TEST(OffReader, RejectsMissingCounts) {
  TempDir dir;
  const auto path = dir.write("m.off", "OFF\n# only a comment\n");
  EXPECT_TRUE(error_is(input_error([&] { open_point_reader(path); }), path, "line 2", "missing the counts line"));
}

TEST(OffReader, RejectsNanCoordinate) {
  TempDir dir;
  const auto path = dir.write("m.off", "OFF\n2 0 0\n1 2 3\n4 inf 6\n");
  EXPECT_TRUE(
      error_is(input_error([&] { read_all_points(path); }), path, "line 4", "NaN or infinite coordinate: 'inf'"));
}

TEST(OffReader, ZeroVerticesMeansNoPoints) {
  TempDir dir;
  const auto path = dir.write("m.off", "OFF\n0 0 0\n");
  EXPECT_TRUE(error_is(input_error([&] { read_all_points(path); }), path, "", "no points"));
}

// ---- OBJ ----

TEST(ObjReader, ReadsVertexLinesOnly) {
  TempDir dir;
  const auto path = dir.write("m.obj",
                              "# obj\nmtllib a.mtl\no thing\nv 1 2 3\nvn 0 0 1\nvt 0.5 0.5\n"
                              "v -4.5 0.25 1e-3 1.0\nv 7 8 9 0.5 0.5 0.5\ng group\nf 1 2 3\ns off\n");
  auto reader = open_point_reader(path);
  EXPECT_FALSE(reader->has_normals());
  EXPECT_FALSE(reader->declared_count());
  EXPECT_EQ(read_all_points(path).points, kThree);
}

TEST(ObjReader, RejectsVertexWithTooFewValues) {
  TempDir dir;
  const auto path = dir.write("m.obj", "v 1 2 3\nv 1 2\n");
  EXPECT_TRUE(error_is(input_error([&] { read_all_points(path); }), path, "line 2",
                       "too few values for 'v': expected 3, found 2"));
}

TEST(ObjReader, RejectsNonNumericCoordinate) {
  TempDir dir;
  const auto path = dir.write("m.obj", "v 1 2 3\n\nv 1 two 3\n");
  EXPECT_TRUE(error_is(input_error([&] { read_all_points(path); }), path, "line 3", "not a number: 'two'"));
}

// ---- detection and opening ----

TEST(DetectPointFormat, UsesTheExtensionCaseInsensitively) {
  EXPECT_EQ(detect_point_format("/nowhere/a.PLY"), PointFormat::ply);
  EXPECT_EQ(detect_point_format("/nowhere/a.xyz"), PointFormat::xyz);
  EXPECT_EQ(detect_point_format("/nowhere/a.Pts"), PointFormat::xyz);
  EXPECT_EQ(detect_point_format("/nowhere/a.txt"), PointFormat::xyz);
  EXPECT_EQ(detect_point_format("/nowhere/a.OFF"), PointFormat::off);
  EXPECT_EQ(detect_point_format("/nowhere/a.obj"), PointFormat::obj);
}

TEST(DetectPointFormat, SniffsTheContentWithoutKnownExtension) {
  TempDir dir;
  EXPECT_EQ(detect_point_format(dir.write("a.dat", "ply\r\nformat ascii 1.0\n")), PointFormat::ply);
  EXPECT_EQ(detect_point_format(dir.write("b.dat", "# c\nOFF\n1 0 0\n0 0 0\n")), PointFormat::off);
  EXPECT_EQ(detect_point_format(dir.write("c.dat", "# c\nv 1 2 3\n")), PointFormat::obj);
  EXPECT_EQ(detect_point_format(dir.write("d", "\n-1.5 2 3\n")), PointFormat::xyz);
}

TEST(DetectPointFormat, RejectsUnknownContent) {
  TempDir dir;
  const auto path = dir.write("a.dat", "hello world\n");
  EXPECT_TRUE(error_is(input_error([&] { detect_point_format(path); }), path, "", "unknown format"));
  const auto comments = dir.write("b.dat", "# only\n# comments\n");
  EXPECT_TRUE(error_is(input_error([&] { detect_point_format(comments); }), comments, "", "unknown format"));
}

TEST(DetectPointFormat, RejectsEmptyFile) {
  TempDir dir;
  const auto path = dir.write("a.dat", "");
  EXPECT_TRUE(error_is(input_error([&] { detect_point_format(path); }), path, "", "empty file"));
}

TEST(OpenPointReader, RejectsMissingFile) {
  TempDir dir;
  const auto path = dir.file("missing.xyz");
  EXPECT_TRUE(error_is(input_error([&] { open_point_reader(path); }), path, "", "cannot open"));
}

TEST(OpenPointReader, RejectsDirectory) {
  TempDir dir;
  const auto path = dir.file("folder.xyz");
  std::filesystem::create_directory(path);
  EXPECT_TRUE(error_is(input_error([&] { open_point_reader(path); }), path, "", "is a directory"));
}

TEST(OpenPointReader, RejectsEmptyFileOfEveryFormat) {
  TempDir dir;
  for (const char* name : {"e.ply", "e.xyz", "e.off", "e.obj"}) {
    const auto path = dir.write(name, "");
    EXPECT_TRUE(error_is(input_error([&] { open_point_reader(path); }), path, "", "empty file"));
  }
}

TEST(OpenPointReader, FormatArgumentOverridesTheExtension) {
  TempDir dir;
  const auto path = dir.write("points.ply", "1 2 3\n");
  EXPECT_EQ(open_point_reader(path, PointFormat::xyz)->format(), PointFormat::xyz);
  EXPECT_EQ(read_all_points(path, PointFormat::xyz).points, (std::vector<Vec3>{{1, 2, 3}}));
  EXPECT_FALSE(input_error([&] { read_all_points(path); }).empty());
}

TEST(PointReader, RejectsZeroMaxPoints) {
  TempDir dir;
  auto reader = open_point_reader(dir.write("p.xyz", "1 2 3\n"));
  PointBatch batch;
  EXPECT_THROW(reader->read(batch, 0), std::invalid_argument);
}

TEST(PointReader, ReplacesTheBatchContents) {
  TempDir dir;
  auto reader = open_point_reader(dir.write("p.xyz", "1 2 3\n4 5 6\n"));
  PointBatch batch;
  batch.points = {{9, 9, 9}, {9, 9, 9}, {9, 9, 9}};
  EXPECT_EQ(reader->read(batch, 1), 1u);
  EXPECT_EQ(batch.points, (std::vector<Vec3>{{1, 2, 3}}));
}

// ---- batching: the same points for any batch size, in every format ----

class Batching : public ::testing::TestWithParam<std::string> {};

std::string file_with_points(const TempDir& dir, const std::string& format, std::size_t count) {
  std::string body;
  for (std::size_t i = 0; i < count; ++i)
    body += std::to_string(i) + " " + std::to_string(i * 0.5) + " -" + std::to_string(i) + "\n";
  if (format == "xyz") return dir.write("p.xyz", body);
  if (format == "off") return dir.write("p.off", "OFF\n" + std::to_string(count) + " 0 0\n" + body);
  if (format == "obj") {
    std::string obj;
    for (std::size_t i = 0; i < count; ++i)
      obj += "v " + std::to_string(i) + " " + std::to_string(i * 0.5) + " -" + std::to_string(i) + "\n";
    return dir.write("p.obj", obj);
  }
  return dir.write("p.ply", "ply\nformat ascii 1.0\nelement vertex " + std::to_string(count) +
                                "\nproperty float x\nproperty float y\nproperty float z\nend_header\n" + body);
}

TEST_P(Batching, GivesTheSamePointsForAnyBatchSize) {
  TempDir dir;
  const std::size_t count = 50;
  const auto path = file_with_points(dir, GetParam(), count);
  const PointBatch one = read_in_batches(path, 1);
  ASSERT_EQ(one.points.size(), count);
  EXPECT_EQ(one.points[17], (Vec3{17, 8.5, -17}));
  EXPECT_EQ(read_in_batches(path, 7).points, one.points);
  EXPECT_EQ(read_in_batches(path, 50).points, one.points);
  EXPECT_EQ(read_in_batches(path, 1 << 20).points, one.points);
}

INSTANTIATE_TEST_SUITE_P(Formats, Batching, ::testing::Values("xyz", "off", "obj", "ply"));

// ---- robustness: every prefix of a valid file reads or throws InputError ----

TEST(PointReader, EveryPrefixOfATextFileReadsOrThrowsInputError) {
  TempDir dir;
  const std::string xyz = "# c\n1.5 2 3 0 0 1\n4 5 6 0 1 0\n";
  const std::string off = "NOFF\n2 1 0\n1 2 3 0 0 1\n4 5 6 1 0 0\n3 0 1 1\n";
  const std::string obj = "v 1 2 3\nv 4.25 5 6\nf 1 2 2\n";
  for (const auto& [name, text] : {std::pair{"p.xyz", xyz}, std::pair{"p.off", off}, std::pair{"p.obj", obj}}) {
    for (std::size_t n = 0; n < text.size(); ++n) {
      const auto path = dir.write(name, text.substr(0, n));
      try {
        read_all_points(path);
      } catch (const InputError&) {
      } catch (const std::exception& e) {
        ADD_FAILURE() << name << " cut at " << n << ": " << e.what();
      }
    }
  }
}

// ---- the shared datasets ----

std::string dataset(const std::string& name) { return std::string(CONVECT_DATASETS_DIR) + "/" + name; }

TEST(PointDatasets, ReadsOffVertexCounts) {
  EXPECT_EQ(read_all_points(dataset("triceratops.off")).points.size(), 2832u);
  EXPECT_EQ(read_all_points(dataset("knot2.off")).points.size(), 5760u);
  EXPECT_EQ(read_all_points(dataset("mech-holes-shark.off")).points.size(), 5246u);
}

TEST(PointDatasets, ReadsKittenWithNormals) {
  const PointBatch kitten = read_all_points(dataset("kitten.xyz"));
  ASSERT_EQ(kitten.points.size(), 5210u);
  ASSERT_EQ(kitten.normals.size(), 5210u);
  EXPECT_EQ(kitten.points[0], (Vec3{-0.0721898, -0.159749, -0.108444}));
  EXPECT_EQ(kitten.normals[0], (Vec3{0.340472, 0.937712, -0.0690972}));
}

TEST(PointDatasets, ReadsSphereAndBlobby) {
  const PointBatch sphere = read_all_points(dataset("sphere_20k.xyz"));
  EXPECT_EQ(sphere.points.size(), 21000u);
  EXPECT_TRUE(sphere.normals.empty());
  // blobby has six columns whose last three are zero: they are read as (zero) normals.
  const PointBatch blobby = read_all_points(dataset("blobby.xyz"));
  EXPECT_EQ(blobby.points.size(), 3288u);
  EXPECT_EQ(blobby.normals.size(), 3288u);
}

TEST(PointDatasets, ReadsInSmallBatchesLikeInOne) {
  EXPECT_EQ(read_in_batches(dataset("knot2.off"), 7).points, read_all_points(dataset("knot2.off")).points);
}

}  // namespace
}  // namespace convect::core
