// Point reading of PLY files: the three encodings, every scalar type, skipped properties and
// elements, normals, header errors and body errors.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "convect/core/error.hpp"
#include "convect/core/mesh_io.hpp"
#include "convect/core/point_reader.hpp"
#include "io_test_support.hpp"

namespace convect::core {
namespace {

using test::Bytes;
using test::error_is;
using test::input_error;
using test::read_in_batches;
using test::TempDir;

std::string header(const std::string& format, const std::string& elements) {
  return "ply\nformat " + format + " 1.0\n" + elements + "end_header\n";
}

const std::string kXyzFloat = "element vertex 2\nproperty float x\nproperty float y\nproperty float z\n";

// ---- ascii ----

TEST(PlyAscii, ReadsVertices) {
  TempDir dir;
  const auto path = dir.write("p.ply", header("ascii", kXyzFloat) + "1 2 3\n-0.5 1e-3 7\n");
  auto reader = open_point_reader(path);
  EXPECT_EQ(reader->declared_count(), 2u);
  EXPECT_FALSE(reader->has_normals());
  EXPECT_EQ(read_all_points(path).points, (std::vector<Vec3>{{1, 2, 3}, {-0.5, 1e-3, 7}}));
}

TEST(PlyAscii, SkipsOtherPropertiesAndKeepsNormals) {
  TempDir dir;
  const auto path = dir.write("p.ply", header("ascii",
                                              "comment made by hand\nobj_info scanner 1\n"
                                              "element vertex 2\nproperty uchar red\nproperty double x\n"
                                              "property float nx\nproperty double y\nproperty float ny\n"
                                              "property double z\nproperty float nz\nproperty list uchar int extra\n") +
                                           "255 1 0 2 0 3 1 2 7 8\n0 4 1 5 0 6 0 0\n");
  auto reader = open_point_reader(path);
  EXPECT_TRUE(reader->has_normals());
  const PointBatch batch = read_all_points(path);
  EXPECT_EQ(batch.points, (std::vector<Vec3>{{1, 2, 3}, {4, 5, 6}}));
  EXPECT_EQ(batch.normals, (std::vector<Vec3>{{0, 0, 1}, {1, 0, 0}}));
}

TEST(PlyAscii, IgnoresIncompleteNormals) {
  TempDir dir;
  const auto path = dir.write("p.ply", header("ascii",
                                              "element vertex 1\nproperty float x\nproperty float y\n"
                                              "property float z\nproperty float nx\nproperty float ny\n") +
                                           "1 2 3 4 5\n");
  EXPECT_FALSE(open_point_reader(path)->has_normals());
  EXPECT_TRUE(read_all_points(path).normals.empty());
}

TEST(PlyAscii, SkipsFaceElementBeforeVertices) {
  TempDir dir;
  const auto path =
      dir.write("p.ply", header("ascii", "element face 2\nproperty list uchar int vertex_indices\n" + kXyzFloat) +
                             "3 0 1 2\n4 0 1 2 3\n1 2 3\n4 5 6\n");
  EXPECT_EQ(read_all_points(path).points, (std::vector<Vec3>{{1, 2, 3}, {4, 5, 6}}));
}

TEST(PlyAscii, RejectsTruncatedElementAfterVertices) {
  TempDir dir;
  const auto path = dir.write("p.ply", header("ascii", kXyzFloat + "element face 2\nproperty list uchar int vertex_indices\n") +
                                           "1 2 3\n4 5 6\n3 0 1 1\n");
  EXPECT_TRUE(error_is(input_error([&] { read_all_points(path); }), path, "", "truncated: expected 2 faces, file ends after 1"));
}

TEST(PlyAscii, RejectsASecondElementOfTheSameName) {
  TempDir dir;
  const auto path = dir.write("p.ply", header("ascii", kXyzFloat + kXyzFloat) + "1 2 3\n4 5 6\n1 2 3\n4 5 6\n");
  EXPECT_TRUE(error_is(input_error([&] { read_all_points(path); }), path, "line 7", "second element 'vertex'"));
}

TEST(PlyAscii, RejectsFewerVertexLinesThanDeclared) {
  TempDir dir;
  const auto path =
      dir.write("p.ply", header("ascii", "element vertex 3\nproperty float x\nproperty float y\nproperty float z\n") +
                             "1 2 3\n4 5 6\n");
  EXPECT_TRUE(error_is(input_error([&] { read_all_points(path); }), path, "line 10",
                       "truncated: expected 3 vertices, file ends after 2"));
}

TEST(PlyAscii, RejectsMoreVertexLinesThanDeclared) {
  TempDir dir;
  const auto path = dir.write("p.ply", header("ascii", kXyzFloat) + "1 2 3\n4 5 6\n7 8 9\n\n");
  EXPECT_TRUE(
      error_is(input_error([&] { read_all_points(path); }), path, "line 10", "more data than the header declares"));
}

TEST(PlyAscii, RejectsTooManyValuesOnALine) {
  TempDir dir;
  const auto path = dir.write("p.ply", header("ascii", kXyzFloat) + "1 2 3\n4 5 6 7\n");
  EXPECT_TRUE(error_is(input_error([&] { read_all_points(path); }), path, "line 9",
                       "too many values for vertex 1: expected 3, found 4"));
}

TEST(PlyAscii, RejectsTooFewValuesOnALine) {
  TempDir dir;
  const auto path = dir.write("p.ply", header("ascii", kXyzFloat) + "1 2\n4 5 6\n");
  EXPECT_TRUE(error_is(input_error([&] { read_all_points(path); }), path, "line 8",
                       "too few values for vertex 0: property 'z' missing"));
}

TEST(PlyAscii, RejectsNonNumericValue) {
  TempDir dir;
  const auto path = dir.write("p.ply", header("ascii", kXyzFloat) + "1 2 3\n4 five 6\n");
  EXPECT_TRUE(error_is(input_error([&] { read_all_points(path); }), path, "line 9", "not a number: 'five'"));
}

TEST(PlyAscii, RejectsNanCoordinate) {
  TempDir dir;
  const auto path = dir.write("p.ply", header("ascii", kXyzFloat) + "1 2 3\n4 NaN 6\n");
  EXPECT_TRUE(
      error_is(input_error([&] { read_all_points(path); }), path, "line 9", "NaN or infinite coordinate in vertex 1"));
}

TEST(PlyAscii, RejectsBadListLength) {
  TempDir dir;
  const auto path =
      dir.write("p.ply", header("ascii", "element face 1\nproperty list uchar int vertex_indices\n" + kXyzFloat) +
                             "-1 0\n1 2 3\n4 5 6\n");
  EXPECT_TRUE(error_is(input_error([&] { read_all_points(path); }), path, "line 10", "bad list length: '-1'"));
}

TEST(PlyAscii, ZeroVerticesMeansNoPoints) {
  TempDir dir;
  const auto path = dir.write("p.ply", header("ascii",
                                              "element vertex 0\nproperty float x\nproperty float y\n"
                                              "property float z\n"));
  EXPECT_TRUE(error_is(input_error([&] { read_all_points(path); }), path, "", "no points"));
}

// ---- binary ----

struct Encoding {
  const char* name;
  bool big_endian;
};

class PlyBinary : public ::testing::TestWithParam<Encoding> {
 protected:
  Bytes bytes() const { return Bytes(GetParam().big_endian); }
  std::string head(const std::string& elements) const { return header(GetParam().name, elements); }
};

TEST_P(PlyBinary, ReadsFloatVertices) {
  TempDir dir;
  Bytes b = bytes();
  b.text(head(kXyzFloat)).put(1.5f).put(-2.0f).put(3.25f).put(0.1f).put(0.2f).put(0.3f);
  const auto path = dir.write("p.ply", b.str());
  EXPECT_EQ(read_all_points(path).points,
            (std::vector<Vec3>{{1.5, -2, 3.25}, {double(0.1f), double(0.2f), double(0.3f)}}));
}

TEST_P(PlyBinary, ReadsDoubleVerticesExactly) {
  TempDir dir;
  Bytes b = bytes();
  b.text(head("element vertex 2\nproperty double x\nproperty double y\nproperty double z\n"));
  b.put(0.1).put(1.0 / 3).put(-1e300).put(4.0).put(5e-300).put(6.0);
  const auto path = dir.write("p.ply", b.str());
  EXPECT_EQ(read_all_points(path).points, (std::vector<Vec3>{{0.1, 1.0 / 3, -1e300}, {4, 5e-300, 6}}));
}

TEST_P(PlyBinary, SkipsExtraPropertiesAndKeepsNormals) {
  TempDir dir;
  Bytes b = bytes();
  b.text(
      head("element vertex 2\nproperty float nx\nproperty uchar red\nproperty float x\nproperty float ny\n"
           "property float y\nproperty short label\nproperty float z\nproperty float nz\n"));
  for (int i = 0; i < 2; ++i)
    b.put(0.0f)
        .put(std::uint8_t{200})
        .put(float(i))
        .put(1.0f)
        .put(float(i + 10))
        .put(std::int16_t{-7})
        .put(float(i + 20))
        .put(0.0f);
  const auto path = dir.write("p.ply", b.str());
  const PointBatch batch = read_all_points(path);
  EXPECT_EQ(batch.points, (std::vector<Vec3>{{0, 10, 20}, {1, 11, 21}}));
  EXPECT_EQ(batch.normals, (std::vector<Vec3>{{0, 1, 0}, {0, 1, 0}}));
}

TEST_P(PlyBinary, SkipsFaceElementBeforeVertices) {
  TempDir dir;
  Bytes b = bytes();
  b.text(
      head("element face 2\nproperty list uchar int vertex_indices\nproperty uchar flags\n"
           "element material 1\nproperty list uint float values\n" +
           kXyzFloat));
  b.put(std::uint8_t{3}).put(0).put(1).put(2).put(std::uint8_t{9});
  b.put(std::uint8_t{4}).put(0).put(1).put(2).put(3).put(std::uint8_t{9});
  b.put(std::uint32_t{2}).put(1.0f).put(2.0f);
  b.put(1.0f).put(2.0f).put(3.0f).put(4.0f).put(5.0f).put(6.0f);
  const auto path = dir.write("p.ply", b.str());
  EXPECT_EQ(read_all_points(path).points, (std::vector<Vec3>{{1, 2, 3}, {4, 5, 6}}));
}

TEST_P(PlyBinary, SkipsFixedSizeElementBeforeVertices) {
  TempDir dir;
  Bytes b = bytes();
  b.text(head("element camera 3\nproperty double a\nproperty int b\n" + kXyzFloat));
  for (int i = 0; i < 3; ++i) b.put(99.0).put(i);
  b.put(1.0f).put(2.0f).put(3.0f).put(4.0f).put(5.0f).put(6.0f);
  EXPECT_EQ(read_all_points(dir.write("p.ply", b.str())).points, (std::vector<Vec3>{{1, 2, 3}, {4, 5, 6}}));
}

TEST_P(PlyBinary, SkipsElementsAfterVertices) {
  TempDir dir;
  Bytes b = bytes();
  b.text(head(kXyzFloat + "element face 1\nproperty list uchar int vertex_indices\nelement camera 2\nproperty double a\n"));
  b.put(1.0f).put(2.0f).put(3.0f).put(4.0f).put(5.0f).put(6.0f);
  b.put(std::uint8_t{3}).put(0).put(1).put(1);
  b.put(1.0).put(2.0);
  EXPECT_EQ(read_all_points(dir.write("p.ply", b.str())).points, (std::vector<Vec3>{{1, 2, 3}, {4, 5, 6}}));
}

TEST_P(PlyBinary, RejectsTruncatedElementAfterVertices) {
  // The file is cut short after its vertices: read, they would pass for the whole.
  TempDir dir;
  Bytes b = bytes();
  b.text(head(kXyzFloat + "element face 2\nproperty list uchar int vertex_indices\n"));
  const std::size_t body = b.size();
  b.put(1.0f).put(2.0f).put(3.0f).put(4.0f).put(5.0f).put(6.0f);
  b.put(std::uint8_t{3}).put(0).put(1).put(1).put(std::uint8_t{3}).put(0);
  const auto path = dir.write("p.ply", b.str());
  EXPECT_TRUE(error_is(input_error([&] { read_all_points(path); }), path, "byte " + std::to_string(body + 24 + 13),
                       "truncated: expected 2 faces, file ends after 1"));
}

TEST_P(PlyBinary, RejectsBytesAfterTheLastElement) {
  // More vertices than the header declares (a wrong count) must not be dropped unseen.
  TempDir dir;
  Bytes b = bytes();
  b.text(head(kXyzFloat));
  const std::size_t body = b.size();
  b.put(1.0f).put(2.0f).put(3.0f).put(4.0f).put(5.0f).put(6.0f).put(7.0f).put(8.0f).put(9.0f);
  const auto path = dir.write("p.ply", b.str());
  EXPECT_TRUE(error_is(input_error([&] { read_all_points(path); }), path, "byte " + std::to_string(body + 24),
                       "more data than the header declares (12 bytes after the last element)"));
  EXPECT_TRUE(error_is(input_error([&] { read_mesh(path); }), path, "byte " + std::to_string(body + 24),
                       "more data than the header declares"));
  // A closing newline is no data.
  Bytes closed = bytes();
  closed.text(head(kXyzFloat));
  closed.put(1.0f).put(2.0f).put(3.0f).put(4.0f).put(5.0f).put(6.0f).text("\r\n");
  EXPECT_EQ(read_all_points(dir.write("q.ply", closed.str())).points, (std::vector<Vec3>{{1, 2, 3}, {4, 5, 6}}));
}

TEST_P(PlyBinary, ReadsListPropertyInsideVertexElement) {
  TempDir dir;
  Bytes b = bytes();
  b.text(
      head("element vertex 2\nproperty float x\nproperty list ushort double tags\nproperty float y\n"
           "property float z\n"));
  b.put(1.0f).put(std::uint16_t{2}).put(8.0).put(9.0).put(2.0f).put(3.0f);
  b.put(4.0f).put(std::uint16_t{0}).put(5.0f).put(6.0f);
  const auto path = dir.write("p.ply", b.str());
  EXPECT_EQ(read_all_points(path).points, (std::vector<Vec3>{{1, 2, 3}, {4, 5, 6}}));
  EXPECT_EQ(read_in_batches(path, 1).points, read_all_points(path).points);
}

TEST_P(PlyBinary, ReadsInAnyBatchSize) {
  TempDir dir;
  Bytes b = bytes();
  const int count = 100;
  b.text(head("element vertex " + std::to_string(count) +
              "\nproperty double x\nproperty double y\n"
              "property double z\n"));
  for (int i = 0; i < count; ++i) b.put(i * 0.1).put(-i * 1.0).put(i * 1e-9);
  const auto path = dir.write("p.ply", b.str());
  const PointBatch one = read_in_batches(path, 1);
  ASSERT_EQ(one.points.size(), 100u);
  EXPECT_EQ(one.points[42], (Vec3{42 * 0.1, -42.0, 42 * 1e-9}));
  EXPECT_EQ(read_in_batches(path, 7).points, one.points);
  EXPECT_EQ(read_in_batches(path, 100000).points, one.points);
}

TEST_P(PlyBinary, RejectsTruncatedBody) {
  TempDir dir;
  Bytes b = bytes();
  b.text(head("element vertex 3\nproperty float x\nproperty float y\nproperty float z\n"));
  const std::size_t body = b.size();
  b.put(1.0f).put(2.0f).put(3.0f).put(4.0f).put(5.0f).put(6.0f);
  const auto path = dir.write("p.ply", b.str());
  EXPECT_TRUE(error_is(input_error([&] { read_all_points(path); }), path, "byte " + std::to_string(body + 24),
                       "truncated: expected 3 vertices, file ends after 2"));
}

TEST_P(PlyBinary, RejectsBodyCutInsideANumber) {
  TempDir dir;
  Bytes b = bytes();
  b.text(head("element vertex 2\nproperty double x\nproperty double y\nproperty double z\n"));
  const std::size_t body = b.size();
  b.put(1.0).put(2.0).put(3.0).put(4.0).put(5.0);
  const auto path = dir.write("p.ply", b.str() + "abc");
  EXPECT_TRUE(error_is(input_error([&] { read_all_points(path); }), path, "byte " + std::to_string(body + 24),
                       "truncated: expected 2 vertices, file ends after 1"));
}

TEST_P(PlyBinary, RejectsTruncatedElementBeforeVertices) {
  TempDir dir;
  Bytes b = bytes();
  b.text(head("element face 2\nproperty list uchar int vertex_indices\n" + kXyzFloat));
  const std::size_t body = b.size();
  b.put(std::uint8_t{3}).put(0).put(1).put(2).put(std::uint8_t{3}).put(0);
  const auto path = dir.write("p.ply", b.str());
  EXPECT_TRUE(error_is(input_error([&] { read_all_points(path); }), path, "byte " + std::to_string(body + 13),
                       "truncated: expected 2 faces, file ends after 1"));
}

TEST_P(PlyBinary, RejectsTruncatedFixedSizeElementBeforeVertices) {
  TempDir dir;
  Bytes b = bytes();
  b.text(head("element camera 3\nproperty double a\n" + kXyzFloat));
  const std::size_t body = b.size();
  b.put(1.0).put(2.0).put(std::int32_t{3});
  const auto path = dir.write("p.ply", b.str());
  EXPECT_TRUE(error_is(input_error([&] { read_all_points(path); }), path, "byte " + std::to_string(body + 16),
                       "truncated: expected 3 cameras, file ends after 2"));
}

TEST_P(PlyBinary, RejectsNanCoordinateNamingTheVertex) {
  TempDir dir;
  Bytes b = bytes();
  b.text(head(kXyzFloat));
  const std::size_t body = b.size();
  b.put(1.0f).put(2.0f).put(3.0f).put(4.0f).put(std::numeric_limits<float>::quiet_NaN()).put(6.0f);
  const auto path = dir.write("p.ply", b.str());
  EXPECT_TRUE(error_is(input_error([&] { read_all_points(path); }), path, "byte " + std::to_string(body + 12),
                       "NaN or infinite coordinate in vertex 1"));
}

TEST_P(PlyBinary, RejectsInfiniteNormal) {
  TempDir dir;
  Bytes b = bytes();
  b.text(head(kXyzFloat + "property float nx\nproperty float ny\nproperty float nz\n"));
  const std::size_t body = b.size();
  b.put(1.0f).put(2.0f).put(3.0f).put(0.0f).put(std::numeric_limits<float>::infinity()).put(0.0f);
  const auto path = dir.write("p.ply", b.str());
  EXPECT_TRUE(error_is(input_error([&] { read_all_points(path); }), path, "byte " + std::to_string(body),
                       "NaN or infinite normal in vertex 0"));
}

TEST_P(PlyBinary, EveryProperPrefixThrowsInputError) {
  TempDir dir;
  Bytes b = bytes();
  b.text(head("element face 1\nproperty list uchar int vertex_indices\n" + kXyzFloat));
  b.put(std::uint8_t{3}).put(0).put(1).put(2);
  b.put(1.0f).put(2.0f).put(3.0f).put(4.0f).put(5.0f).put(6.0f);
  const std::string full = b.str();
  ASSERT_EQ(read_all_points(dir.write("full.ply", full)).points.size(), 2u);
  for (std::size_t n = 0; n < full.size(); ++n) {
    const auto path = dir.write("cut.ply", full.substr(0, n));
    EXPECT_FALSE(input_error([&] { read_all_points(path); }).empty()) << "cut at " << n;
  }
}

INSTANTIATE_TEST_SUITE_P(Endianness, PlyBinary,
                         ::testing::Values(Encoding{"binary_little_endian", false},
                                           Encoding{"binary_big_endian", true}),
                         [](const auto& info) { return std::string(info.param.big_endian ? "Big" : "Little"); });

// Every scalar type name for the coordinates, in both byte orders.
struct TypeCase {
  const char* name;
  double (*write)(Bytes&, int value);  // writes `value` converted to that type; returns what it became
};

template <class T>
double put_as(Bytes& b, int value) {
  b.put(static_cast<T>(value));
  return static_cast<double>(static_cast<T>(value));
}

class PlyScalarType : public ::testing::TestWithParam<std::tuple<TypeCase, bool>> {};

TEST_P(PlyScalarType, ReadsCoordinatesOfThatType) {
  const auto& [type, big_endian] = GetParam();
  TempDir dir;
  Bytes b(big_endian);
  const std::string t = type.name;
  b.text(header(big_endian ? "binary_big_endian" : "binary_little_endian",
                "element vertex 2\nproperty " + t + " x\nproperty " + t + " y\nproperty " + t + " z\n"));
  std::vector<Vec3> expected;
  for (const int base : {-3, 100}) {
    const double x = type.write(b, base);  // -3 stays -3 in signed types and wraps in unsigned ones
    const double y = type.write(b, base + 1);
    const double z = type.write(b, 120);
    expected.push_back({x, y, z});
  }
  EXPECT_EQ(read_all_points(dir.write("p.ply", b.str())).points, expected);
}

INSTANTIATE_TEST_SUITE_P(
    Types, PlyScalarType,
    ::testing::Combine(
        ::testing::Values(TypeCase{"char", put_as<std::int8_t>}, TypeCase{"int8", put_as<std::int8_t>},
                          TypeCase{"uchar", put_as<std::uint8_t>}, TypeCase{"uint8", put_as<std::uint8_t>},
                          TypeCase{"short", put_as<std::int16_t>}, TypeCase{"int16", put_as<std::int16_t>},
                          TypeCase{"ushort", put_as<std::uint16_t>}, TypeCase{"uint16", put_as<std::uint16_t>},
                          TypeCase{"int", put_as<std::int32_t>}, TypeCase{"int32", put_as<std::int32_t>},
                          TypeCase{"uint", put_as<std::uint32_t>}, TypeCase{"uint32", put_as<std::uint32_t>},
                          TypeCase{"float", put_as<float>}, TypeCase{"float32", put_as<float>},
                          TypeCase{"double", put_as<double>}, TypeCase{"float64", put_as<double>}),
        ::testing::Bool()),
    [](const auto& info) {
      return std::string(std::get<0>(info.param).name) + (std::get<1>(info.param) ? "_Big" : "_Little");
    });

// ---- header errors ----

std::string header_error(const TempDir& dir, const std::string& text, std::string& path) {
  path = dir.write("h.ply", text);
  return input_error([&] { open_point_reader(path); });
}

TEST(PlyHeader, RejectsFirstLineOtherThanPly) {
  TempDir dir;
  std::string path;
  const auto message = header_error(dir, "plyx\nformat ascii 1.0\nend_header\n", path);
  EXPECT_TRUE(error_is(message, path, "line 1", "not a PLY file"));
}

TEST(PlyHeader, RejectsBadFormatLine) {
  TempDir dir;
  std::string path;
  EXPECT_TRUE(error_is(header_error(dir, "ply\nformat ascii\n" + kXyzFloat + "end_header\n", path), path, "line 2",
                       "bad format line"));
  EXPECT_TRUE(error_is(header_error(dir, "ply\nformat binary 1.0\n" + kXyzFloat + "end_header\n", path), path, "line 2",
                       "unknown encoding 'binary'"));
  EXPECT_TRUE(error_is(header_error(dir, "ply\nformat ascii 2.0\n" + kXyzFloat + "end_header\n", path), path, "line 2",
                       "unsupported version '2.0'"));
}

TEST(PlyHeader, RejectsMissingFormatLine) {
  TempDir dir;
  std::string path;
  EXPECT_TRUE(
      error_is(header_error(dir, "ply\n" + kXyzFloat + "end_header\n", path), path, "line 6", "no format line"));
}

TEST(PlyHeader, RejectsUnknownPropertyType) {
  TempDir dir;
  std::string path;
  EXPECT_TRUE(
      error_is(header_error(dir, header("ascii", "element vertex 1\nproperty float x\nproperty real y\n"), path), path,
               "line 5", "unknown property type 'real'"));
}

TEST(PlyHeader, RejectsFloatListLength) {
  TempDir dir;
  std::string path;
  EXPECT_TRUE(
      error_is(header_error(dir, header("ascii", kXyzFloat + "element face 1\nproperty list float int i\n"), path),
               path, "line 8", "list length type must be an integer type"));
}

TEST(PlyHeader, RejectsMissingCoordinate) {
  TempDir dir;
  std::string path;
  EXPECT_TRUE(
      error_is(header_error(dir, header("ascii", "element vertex 1\nproperty float x\nproperty float z\n"), path), path,
               "line 3", "element 'vertex' has no property 'y'"));
}

TEST(PlyHeader, RejectsCoordinateThatIsAList) {
  TempDir dir;
  std::string path;
  EXPECT_TRUE(error_is(header_error(dir,
                                    header("ascii",
                                           "element vertex 1\nproperty list uchar float x\n"
                                           "property float y\nproperty float z\n"),
                                    path),
                       path, "line 3", "property 'x' of element 'vertex' is a list"));
}

TEST(PlyHeader, RejectsMissingVertexElement) {
  TempDir dir;
  std::string path;
  EXPECT_TRUE(error_is(header_error(dir, header("ascii", "element point 1\nproperty float x\n"), path), path, "line 5",
                       "no 'vertex' element"));
}

TEST(PlyHeader, RejectsMissingEndHeader) {
  TempDir dir;
  std::string path;
  EXPECT_TRUE(error_is(header_error(dir, "ply\nformat ascii 1.0\n" + kXyzFloat, path), path, "line 6",
                       "header ends without 'end_header'"));
}

TEST(PlyHeader, RejectsPropertyBeforeElement) {
  TempDir dir;
  std::string path;
  EXPECT_TRUE(
      error_is(header_error(dir, "ply\nformat ascii 1.0\nproperty float x\n" + kXyzFloat + "end_header\n", path), path,
               "line 3", "property before any element"));
}

TEST(PlyHeader, RejectsUnknownKeywordAndBadElementLine) {
  TempDir dir;
  std::string path;
  EXPECT_TRUE(error_is(header_error(dir, header("ascii", "elephant vertex 1\n"), path), path, "line 3",
                       "unknown header keyword 'elephant'"));
  EXPECT_TRUE(error_is(header_error(dir, header("ascii", "element vertex many\n"), path), path, "line 3",
                       "bad element count: 'many'"));
  EXPECT_TRUE(
      error_is(header_error(dir, header("ascii", "element vertex\n"), path), path, "line 3", "bad element line"));
}

TEST(PlyHeader, RejectsGarbageAfterMagicLine) {
  TempDir dir;
  std::string garbage = "ply\n";
  for (int i = 0; i < 3000; ++i) garbage += static_cast<char>((i * 131 + 7) % 256);
  std::string path;
  EXPECT_TRUE(error_is(header_error(dir, garbage, path), path, "line 2", ""));
}

}  // namespace
}  // namespace convect::core
