// write_mesh and read_mesh: formats, exact round trips, the temporary file, and mesh read errors.
#include "convect/core/mesh_io.hpp"
#include "convect/core/mesh_stream_writer.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "convect/core/error.hpp"
#include "convect/core/point_reader.hpp"
#include "io_test_support.hpp"

namespace convect::core {
namespace {

using test::Bytes;
using test::error_is;
using test::input_error;
using test::TempDir;

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream out;
  out << in.rdbuf();
  return out.str();
}

// A tetrahedron whose coordinates need doubles.
Mesh double_tetrahedron() {
  Mesh mesh;
  mesh.vertices = {{0.1, 1.0 / 3, -2.5e10}, {1e-300, 0, 1}, {0, 1, 0.30000000000000004}, {-7, 2.0 / 3, 1e300}};
  mesh.triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  return mesh;
}

// A tetrahedron whose coordinates are all floats.
Mesh float_tetrahedron() {
  Mesh mesh = double_tetrahedron();
  mesh.vertices = {{0.5, 0.25, -2}, {double(0.1f), 0, 1}, {0, 1, 3}, {-7, 1024, 65536}};
  return mesh;
}

struct FormatCase {
  MeshFormat format;
  const char* file_name;
};

class MeshRoundTrip : public ::testing::TestWithParam<FormatCase> {};

TEST_P(MeshRoundTrip, KeepsCoordinatesExactlyAndTriangles) {
  TempDir dir;
  const auto path = dir.file(GetParam().file_name);
  const Mesh mesh = double_tetrahedron();
  write_mesh(path, mesh, GetParam().format);
  const Mesh back = read_mesh(path);
  EXPECT_EQ(back.vertices, mesh.vertices);
  EXPECT_EQ(back.triangles, mesh.triangles);
  EXPECT_TRUE(back.normals.empty());
}

TEST_P(MeshRoundTrip, KeepsFloatCoordinates) {
  TempDir dir;
  const auto path = dir.file(GetParam().file_name);
  const Mesh mesh = float_tetrahedron();
  write_mesh(path, mesh, GetParam().format);
  EXPECT_EQ(read_mesh(path).vertices, mesh.vertices);
}

TEST_P(MeshRoundTrip, LeavesOnlyTheFinalFile) {
  TempDir dir;
  write_mesh(dir.file(GetParam().file_name), double_tetrahedron(), GetParam().format);
  EXPECT_EQ(dir.entries(), std::vector<std::string>{GetParam().file_name});
}

TEST_P(MeshRoundTrip, ReplacesAnExistingFile) {
  TempDir dir;
  const auto path = dir.write(GetParam().file_name, "old contents");
  write_mesh(path, float_tetrahedron(), GetParam().format);
  EXPECT_EQ(read_mesh(path).vertices, float_tetrahedron().vertices);
}

TEST_P(MeshRoundTrip, WritesAnEmptyMesh) {
  TempDir dir;
  const auto path = dir.file(GetParam().file_name);
  write_mesh(path, Mesh{}, GetParam().format);
  const Mesh back = read_mesh(path);
  EXPECT_TRUE(back.vertices.empty());
  EXPECT_TRUE(back.triangles.empty());
}

TEST_P(MeshRoundTrip, PointReaderReadsTheVertices) {
  TempDir dir;
  const auto path = dir.file(GetParam().file_name);
  write_mesh(path, double_tetrahedron(), GetParam().format);
  EXPECT_EQ(read_all_points(path).points, double_tetrahedron().vertices);
}

INSTANTIATE_TEST_SUITE_P(Formats, MeshRoundTrip,
                         ::testing::Values(FormatCase{MeshFormat::ply_binary, "m.ply"},
                                           FormatCase{MeshFormat::ply_ascii, "m.ply"},
                                           FormatCase{MeshFormat::off, "m.off"}, FormatCase{MeshFormat::obj, "m.obj"}),
                         [](const auto& info) {
                           switch (info.param.format) {
                             case MeshFormat::ply_binary:
                               return std::string("PlyBinary");
                             case MeshFormat::ply_ascii:
                               return std::string("PlyAscii");
                             case MeshFormat::off:
                               return std::string("Off");
                             case MeshFormat::obj:
                               return std::string("Obj");
                             case MeshFormat::xyz:
                               return std::string("Xyz");
                           }
                           return std::string("Unknown");
                         });

TEST(WriteMesh, XyzHoldsThePointsExactlyAndNoTriangles) {
  TempDir dir;
  Mesh points{{{0.1, -2e-300, 3}, {1.0 / 3, 7, -0.0}}, {}, {}};
  write_mesh(dir.file("p.xyz"), points, MeshFormat::xyz);
  EXPECT_EQ(read_all_points(dir.file("p.xyz")).points, points.vertices);
  EXPECT_THROW(write_mesh(dir.file("t.xyz"), double_tetrahedron(), MeshFormat::xyz), std::invalid_argument);
  EXPECT_FALSE(std::filesystem::exists(dir.file("t.xyz")));
}

TEST(WriteMesh, PlyNormalsRoundTripAsFloats) {
  TempDir dir;
  Mesh mesh = float_tetrahedron();
  mesh.normals = {{0.1, 0.2, 0.3}, {0, 0, 1}, {-1, 0, 0}, {0.6, 0.8, 0}};
  for (const MeshFormat format : {MeshFormat::ply_binary, MeshFormat::ply_ascii, MeshFormat::off}) {
    const auto path = dir.file("n.ply");
    write_mesh(format == MeshFormat::off ? dir.file("n.off") : path, mesh, format);
    const Mesh back = read_mesh(format == MeshFormat::off ? dir.file("n.off") : path);
    ASSERT_EQ(back.normals.size(), 4u);
    for (std::size_t i = 0; i < 4; ++i) {
      EXPECT_EQ(float(back.normals[i].x), float(mesh.normals[i].x));
      EXPECT_EQ(float(back.normals[i].y), float(mesh.normals[i].y));
      EXPECT_EQ(float(back.normals[i].z), float(mesh.normals[i].z));
    }
    EXPECT_EQ(back.vertices, mesh.vertices);
  }
}

TEST(WriteMesh, ObjNormalsBecomeVnLines) {
  TempDir dir;
  Mesh mesh = float_tetrahedron();
  mesh.normals = {{0, 0, 1}, {0, 1, 0}, {1, 0, 0}, {0, 0, -1}};
  const auto path = dir.file("n.obj");
  write_mesh(path, mesh, MeshFormat::obj);
  const std::string text = slurp(path);
  EXPECT_NE(text.find("\nvn 0 0 -1\n"), std::string::npos);
  EXPECT_NE(text.find("\nf 1//1 3//3 2//2\n"), std::string::npos);
  EXPECT_EQ(read_mesh(path).triangles, mesh.triangles);
}

TEST(WriteMesh, PlyUsesFloatWhenEveryCoordinateIsAFloat) {
  TempDir dir;
  const auto path = dir.file("f.ply");
  const Mesh mesh = float_tetrahedron();
  write_mesh(path, mesh, MeshFormat::ply_binary);
  const std::string bytes = slurp(path);
  EXPECT_NE(bytes.find("format binary_little_endian 1.0\n"), std::string::npos);
  EXPECT_NE(bytes.find("property float x\nproperty float y\nproperty float z\n"), std::string::npos);
  EXPECT_NE(bytes.find("element face 4\nproperty list uchar int vertex_indices\n"), std::string::npos);
  const std::size_t body = bytes.find("end_header\n") + 11;
  EXPECT_EQ(bytes.size() - body, 4 * 12 + 4 * 13u);
}

TEST(WriteMesh, PlyUsesDoubleWhenACoordinateIsNotAFloat) {
  TempDir dir;
  const auto path = dir.file("d.ply");
  Mesh mesh = float_tetrahedron();
  mesh.vertices[3].y = 0.1;
  write_mesh(path, mesh, MeshFormat::ply_binary);
  const std::string bytes = slurp(path);
  EXPECT_NE(bytes.find("property double x\nproperty double y\nproperty double z\n"), std::string::npos);
  const std::size_t body = bytes.find("end_header\n") + 11;
  EXPECT_EQ(bytes.size() - body, 4 * 24 + 4 * 13u);
  EXPECT_EQ(read_mesh(path).vertices, mesh.vertices);
}

TEST(WriteMesh, PlyAsciiHeaderDeclaresNormals) {
  TempDir dir;
  const auto path = dir.file("a.ply");
  Mesh mesh = float_tetrahedron();
  mesh.normals.assign(4, {0, 0, 1});
  write_mesh(path, mesh, MeshFormat::ply_ascii);
  const std::string text = slurp(path);
  EXPECT_EQ(text.rfind("ply\nformat ascii 1.0\n", 0), 0u);
  EXPECT_NE(text.find("property float nx\nproperty float ny\nproperty float nz\n"), std::string::npos);
  EXPECT_NE(text.find("\n0.5 0.25 -2 0 0 1\n"), std::string::npos);
}

TEST(WriteMesh, TheOutputGetsTheUsualPermissions) {
  // Nameless until complete or not, the file is created as fopen would: 0666 less the umask.
  TempDir dir;
  const Mesh mesh{{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}}, {}, {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {0, 3, 2}}};
  const mode_t before = ::umask(022);
  write_mesh(dir.file("a.ply"), mesh, MeshFormat::ply_binary);
  ::umask(before);
  struct stat st;
  ASSERT_EQ(::stat(dir.file("a.ply").c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0644u);
  EXPECT_EQ(dir.entries(), (std::vector<std::string>{"a.ply"}));
}

TEST(WriteMesh, FailsWhenTheFolderIsMissingAndLeavesNothing) {
  TempDir dir;
  const auto path = dir.file("missing/out.ply");
  try {
    write_mesh(path, double_tetrahedron(), MeshFormat::ply_binary);
    FAIL() << "no OutputError";
  } catch (const OutputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(path + ": cannot create", 0), 0u) << e.what();
  }
  EXPECT_TRUE(dir.entries().empty());
}

TEST(WriteMesh, FailsWhenTheTargetIsAFolderAndRemovesTheTemporaryFile) {
  TempDir dir;
  const auto path = dir.file("taken.off");
  std::filesystem::create_directory(path);
  EXPECT_THROW(write_mesh(path, double_tetrahedron(), MeshFormat::off), OutputError);
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"taken.off"});
  EXPECT_TRUE(std::filesystem::is_directory(path));
}

TEST(WriteMesh, RejectsTriangleIndexOutOfRange) {
  TempDir dir;
  Mesh mesh = double_tetrahedron();
  mesh.triangles.push_back({0, 1, 4});
  EXPECT_THROW(write_mesh(dir.file("bad.ply"), mesh, MeshFormat::ply_binary), std::invalid_argument);
  EXPECT_TRUE(dir.entries().empty());
}

TEST(WriteMesh, RejectsNormalCountOtherThanVertexCount) {
  TempDir dir;
  Mesh mesh = double_tetrahedron();
  mesh.normals = {{0, 0, 1}};
  EXPECT_THROW(write_mesh(dir.file("bad.ply"), mesh, MeshFormat::ply_binary), std::invalid_argument);
  EXPECT_TRUE(dir.entries().empty());
}

TEST(WriteMesh, RejectsNonFiniteVertex) {
  TempDir dir;
  Mesh mesh = double_tetrahedron();
  mesh.vertices[1].z = std::nan("");
  EXPECT_THROW(write_mesh(dir.file("bad.off"), mesh, MeshFormat::off), std::invalid_argument);
  EXPECT_TRUE(dir.entries().empty());
}

TEST(MeshFormatForPath, UsesTheExtension) {
  EXPECT_EQ(mesh_format_for_path("a/b.ply"), MeshFormat::ply_binary);
  EXPECT_EQ(mesh_format_for_path("B.PLY"), MeshFormat::ply_binary);
  EXPECT_EQ(mesh_format_for_path("c.off"), MeshFormat::off);
  EXPECT_EQ(mesh_format_for_path("c.Obj"), MeshFormat::obj);
  EXPECT_THROW(mesh_format_for_path("c.stl"), OutputError);
  EXPECT_THROW(mesh_format_for_path("noextension"), OutputError);
}

TEST(ParseMeshFormat, KnowsTheCommandLineNames) {
  EXPECT_EQ(parse_mesh_format("ply"), MeshFormat::ply_binary);
  EXPECT_EQ(parse_mesh_format("ply-ascii"), MeshFormat::ply_ascii);
  EXPECT_EQ(parse_mesh_format("off"), MeshFormat::off);
  EXPECT_EQ(parse_mesh_format("obj"), MeshFormat::obj);
  EXPECT_FALSE(parse_mesh_format("stl"));
  EXPECT_FALSE(parse_mesh_format(""));
}

// ---- read_mesh ----

const std::string kSquareVertices = "0 0 0\n1 0 0\n1 1 0\n0 1 0\n0.5 1.5 0\n";
const std::vector<Triangle> kFans = {{0, 1, 2}, {0, 2, 3}, {0, 1, 2}, {0, 2, 4}, {0, 4, 3}};

TEST(ReadMesh, PlyAsciiTriangulatesPolygonsIntoFans) {
  TempDir dir;
  const auto path = dir.write("m.ply",
                              "ply\nformat ascii 1.0\nelement vertex 5\nproperty float x\nproperty float y\n"
                              "property float z\nelement face 2\nproperty list uchar uint vertex_index\n"
                              "end_header\n" +
                                  kSquareVertices + "4 0 1 2 3\n5 0 1 2 4 3\n");
  const Mesh mesh = read_mesh(path);
  EXPECT_EQ(mesh.vertices.size(), 5u);
  EXPECT_EQ(mesh.vertices[4], (Vec3{0.5, 1.5, 0}));
  EXPECT_EQ(mesh.triangles, kFans);
}

TEST(ReadMesh, PlyBinaryReadsFacesBeforeVertices) {
  TempDir dir;
  Bytes b(true);
  b.text(
      "ply\nformat binary_big_endian 1.0\nelement face 2\nproperty uchar flags\n"
      "property list uchar int vertex_indices\nelement vertex 5\nproperty double x\nproperty double y\n"
      "property double z\nend_header\n");
  b.put(std::uint8_t{1}).put(std::uint8_t{4}).put(0).put(1).put(2).put(3);
  b.put(std::uint8_t{1}).put(std::uint8_t{5}).put(0).put(1).put(2).put(4).put(3);
  for (const Vec3& p : std::vector<Vec3>{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0.5, 1.5, 0}})
    b.put(p.x).put(p.y).put(p.z);
  const Mesh mesh = read_mesh(dir.write("m.ply", b.str()));
  EXPECT_EQ(mesh.vertices.size(), 5u);
  EXPECT_EQ(mesh.triangles, kFans);
}

TEST(ReadMesh, PlyRejectsVertexIndexOutOfRange) {
  TempDir dir;
  Bytes b(false);
  b.text(
      "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nelement face 2\nproperty list uchar int vertex_indices\nend_header\n");
  for (int i = 0; i < 9; ++i) b.put(float(i));
  b.put(std::uint8_t{3}).put(0).put(1).put(2);
  const std::size_t second_face = b.size();
  b.put(std::uint8_t{3}).put(0).put(3).put(2);
  const auto path = dir.write("m.ply", b.str());
  EXPECT_TRUE(error_is(input_error([&] { read_mesh(path); }), path, "byte " + std::to_string(second_face),
                       "face 1: vertex index 3 out of range (3 vertices)"));
}

TEST(ReadMesh, PlyRejectsNegativeVertexIndexAndShortFace) {
  TempDir dir;
  const std::string head =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
      "0 0 0\n1 0 0\n0 1 0\n";
  const auto negative = dir.write("n.ply", head + "3 0 -1 2\n");
  EXPECT_TRUE(error_is(input_error([&] { read_mesh(negative); }), negative, "line 13", "vertex index -1 out of range"));
  const auto short_face = dir.write("s.ply", head + "2 0 1\n");
  EXPECT_TRUE(error_is(input_error([&] { read_mesh(short_face); }), short_face, "line 13",
                       "face 0 has 2 vertices (at least 3 needed)"));
}

TEST(ReadMesh, PlyRejectsFaceElementWithoutIndexList) {
  TempDir dir;
  const auto path = dir.write("m.ply",
                              "ply\nformat ascii 1.0\nelement vertex 0\nproperty float x\nproperty float y\n"
                              "property float z\nelement face 0\nproperty int vertex_indices\nend_header\n");
  EXPECT_TRUE(error_is(input_error([&] { read_mesh(path); }), path, "line 7",
                       "element 'face' has no list property 'vertex_indices'"));
}

TEST(ReadMesh, PlyRejectsTruncatedFaces) {
  TempDir dir;
  const auto path = dir.write("m.ply",
                              "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                              "property float z\nelement face 2\nproperty list uchar int vertex_indices\n"
                              "end_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
  EXPECT_TRUE(error_is(input_error([&] { read_mesh(path); }), path, "line 14",
                       "truncated: expected 2 faces, file ends after 1"));
}

TEST(ReadMesh, OffTriangulatesPolygonsAndIgnoresFaceColours) {
  TempDir dir;
  const auto path = dir.write("m.off", "OFF\n5 2 0\n" + kSquareVertices + "4 0 1 2 3 255 0 0\n5 0 1 2 4 3\n");
  const Mesh mesh = read_mesh(path);
  EXPECT_EQ(mesh.vertices.size(), 5u);
  EXPECT_EQ(mesh.triangles, kFans);
}

TEST(ReadMesh, OffRejectsVertexIndexOutOfRange) {
  TempDir dir;
  const auto path = dir.write("m.off", "OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n3 0 1 5\n");
  EXPECT_TRUE(error_is(input_error([&] { read_mesh(path); }), path, "line 7",
                       "face 1: vertex index 5 out of range (3 vertices)"));
}

TEST(ReadMesh, OffRejectsTruncatedFaces) {
  TempDir dir;
  const auto path = dir.write("m.off", "OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
  EXPECT_TRUE(error_is(input_error([&] { read_mesh(path); }), path, "line 7",
                       "truncated: expected 2 faces, file ends after 1"));
  const auto short_line = dir.write("s.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n4 0 1 2\n");
  EXPECT_TRUE(error_is(input_error([&] { read_mesh(short_line); }), short_line, "line 6",
                       "too few values for face 0: expected 4 vertex indices"));
}

TEST(ReadMesh, ObjReadsEveryFaceCornerForm) {
  TempDir dir;
  const auto path = dir.write("m.obj",
                              "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvn 0 0 1\n"
                              "f 1 2 3\nf 1/1 3/1 4/1\nf 1/1/1 2/1/1 3/1/1\nf 1//1 3//1 4//1\n"
                              "f -4 -3 -2 -1\n");
  const Mesh mesh = read_mesh(path);
  EXPECT_EQ(mesh.vertices.size(), 4u);
  EXPECT_TRUE(mesh.normals.empty());
  EXPECT_EQ(mesh.triangles, (std::vector<Triangle>{{0, 1, 2}, {0, 2, 3}, {0, 1, 2}, {0, 2, 3}, {0, 1, 2}, {0, 2, 3}}));
}

TEST(ReadMesh, ObjRelativeIndicesCountFromTheLastVertexSoFar) {
  TempDir dir;
  const auto path = dir.write("m.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -3 -2 -1\nv 5 5 5\nf -1 -2 -3\n");
  EXPECT_EQ(read_mesh(path).triangles, (std::vector<Triangle>{{0, 1, 2}, {3, 2, 1}}));
}

TEST(ReadMesh, ObjAcceptsFacesBeforeTheirVertices) {
  TempDir dir;
  const auto path = dir.write("m.obj", "f 1 2 3\nv 0 0 0\nv 1 0 0\nv 0 1 0\n");
  EXPECT_EQ(read_mesh(path).triangles, (std::vector<Triangle>{{0, 1, 2}}));
}

TEST(ReadMesh, ObjRejectsIndexOutOfRange) {
  TempDir dir;
  const auto path = dir.write("m.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 2 9\n");
  EXPECT_TRUE(
      error_is(input_error([&] { read_mesh(path); }), path, "line 5", "vertex index 9 out of range (3 vertices)"));
  const auto zero = dir.write("z.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n");
  EXPECT_TRUE(error_is(input_error([&] { read_mesh(zero); }), zero, "line 4", "vertex index 0"));
  const auto before = dir.write("b.obj", "v 0 0 0\nv 1 0 0\nf -1 -2 -3\n");
  EXPECT_TRUE(error_is(input_error([&] { read_mesh(before); }), before, "line 3", "refers before the first vertex"));
}

TEST(ReadMesh, ObjRejectsBadCornerAndShortFace) {
  TempDir dir;
  const auto path = dir.write("m.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 x/2 3\n");
  EXPECT_TRUE(error_is(input_error([&] { read_mesh(path); }), path, "line 4", "not an integer: 'x'"));
  const auto short_face = dir.write("s.obj", "v 0 0 0\nv 1 0 0\nf 1 2\n");
  EXPECT_TRUE(error_is(input_error([&] { read_mesh(short_face); }), short_face, "line 3",
                       "face has 2 vertices (at least 3 needed)"));
}

TEST(ReadMesh, RejectsXyzFiles) {
  TempDir dir;
  const auto path = dir.write("p.xyz", "1 2 3\n");
  EXPECT_TRUE(error_is(input_error([&] { read_mesh(path); }), path, "", "not a mesh file"));
}

TEST(ReadMesh, RejectsMissingFile) {
  TempDir dir;
  const auto path = dir.file("none.off");
  EXPECT_TRUE(error_is(input_error([&] { read_mesh(path); }), path, "", "cannot open"));
}

// ---- the shared datasets ----

std::string dataset(const std::string& name) { return std::string(CONVECT_DATASETS_DIR) + "/" + name; }

TEST(MeshDatasets, ReadsOffMeshes) {
  const Mesh triceratops = read_mesh(dataset("triceratops.off"));
  EXPECT_EQ(triceratops.vertices.size(), 2832u);
  EXPECT_EQ(triceratops.triangles.size(), 5660u);
  EXPECT_EQ(triceratops.vertices[0], (Vec3{3.660927, 0.002173, -0.738231}));
  EXPECT_EQ(read_mesh(dataset("knot2.off")).triangles.size(), 11520u);
  EXPECT_EQ(read_mesh(dataset("mech-holes-shark.off")).triangles.size(), 10192u);
}

TEST(MeshDatasets, MeshesRoundTripThroughEveryFormat) {
  TempDir dir;
  const Mesh shark = read_mesh(dataset("mech-holes-shark.off"));
  for (const auto& [format, name] :
       {std::pair{MeshFormat::ply_binary, "s.ply"}, std::pair{MeshFormat::ply_ascii, "a.ply"},
        std::pair{MeshFormat::off, "s.off"}, std::pair{MeshFormat::obj, "s.obj"}}) {
    write_mesh(dir.file(name), shark, format);
    const Mesh back = read_mesh(dir.file(name));
    EXPECT_EQ(back.vertices, shark.vertices) << name;
    EXPECT_EQ(back.triangles, shark.triangles) << name;
  }
  EXPECT_EQ(dir.entries(), (std::vector<std::string>{"a.ply", "s.obj", "s.off", "s.ply"}));
}

}  // namespace
}  // namespace convect::core

namespace convect::core::test {
namespace {

TEST(MeshStreamWriter, WritesTheSameFileAsWriteMesh) {
  TempDir dir;
  const Mesh mesh{{{0, 0, 0}, {1, 0, 0}, {0, 1, 0.1}, {0, 0, 1}}, {}, {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {0, 3, 2}}};
  for (const char* name : {"a.ply", "a.off", "a.obj"}) {
    const std::string streamed = dir.file(std::string("s") + name), direct = dir.file(std::string("d") + name);
    {
      MeshStreamWriter w(streamed, mesh_format_for_path(streamed));
      w.add_vertex(mesh.vertices[0]);
      w.add_vertex(mesh.vertices[1]);
      w.add_vertex(mesh.vertices[2]);
      w.add_triangle(mesh.triangles[0]);
      w.add_vertex(mesh.vertices[3]);
      for (std::size_t i = 1; i < mesh.triangles.size(); ++i) w.add_triangle(mesh.triangles[i]);
      EXPECT_FALSE(std::filesystem::exists(streamed));
      w.finish();
    }
    write_mesh(direct, mesh, mesh_format_for_path(direct));
    std::ifstream a(streamed, std::ios::binary), b(direct, std::ios::binary);
    const std::string sa((std::istreambuf_iterator<char>(a)), {}), sb((std::istreambuf_iterator<char>(b)), {});
    EXPECT_EQ(sa, sb) << name;
  }
  // Only the six finished files remain: the temporaries are gone.
  EXPECT_EQ(dir.entries().size(), 6u);
}

TEST(MeshStreamWriter, AReversedGroupIsWrittenTurned) {
  // Triangles 0 and 2 and vertices 1 and 3 in group 7, triangle 1 in group 8, the rest in none:
  // reversing group 7 turns exactly those triangles and those vertices' normals.
  TempDir dir;
  const Mesh mesh{{{0, 0, 0}, {1, 0, 0}, {0, 1, 0.1}, {0, 0, 1}},
                  {{0, 0, 1}, {0, 1, 0}, {1, 0, 0}, {0.6, 0, 0.8}},
                  {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {0, 3, 2}}};
  const std::uint32_t vertex_group[] = {0, 7, 0, 7}, triangle_group[] = {7, 8, 7, 0};
  const std::string path = dir.file("a.ply");
  MeshStreamWriter w(path, MeshFormat::ply_ascii, true);
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) w.add_vertex(mesh.vertices[i], &mesh.normals[i], vertex_group[i]);
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i) w.add_triangle(mesh.triangles[i], triangle_group[i]);
  w.reverse(7);
  w.finish();
  const Mesh got = read_mesh(path);
  ASSERT_EQ(got.triangles.size(), 4u);
  EXPECT_EQ(got.triangles[0], (Triangle{0, 1, 2}));
  EXPECT_EQ(got.triangles[1], mesh.triangles[1]);
  EXPECT_EQ(got.triangles[2], (Triangle{1, 3, 2}));
  EXPECT_EQ(got.triangles[3], mesh.triangles[3]);
  ASSERT_EQ(got.normals.size(), 4u);
  for (std::size_t i = 0; i < 4; ++i) {
    const double sign = vertex_group[i] == 7 ? -1 : 1;
    EXPECT_EQ(got.normals[i].x, sign * mesh.normals[i].x) << i;
    EXPECT_EQ(got.normals[i].y, sign * mesh.normals[i].y) << i;
    EXPECT_EQ(got.normals[i].z, sign * mesh.normals[i].z) << i;
    EXPECT_EQ(got.vertices[i].z, mesh.vertices[i].z);
  }
}

TEST(MeshStreamWriter, AbandonedWriterLeavesNothing) {
  TempDir dir;
  {
    MeshStreamWriter w(dir.file("x.ply"), MeshFormat::ply_binary);
    w.add_vertex({1, 2, 3});
    // The spool files have no name while the writer works: a process killed now leaves nothing.
    EXPECT_TRUE(dir.entries().empty());
  }
  EXPECT_TRUE(dir.entries().empty());
}

TEST(MeshStreamWriter, MissingFolderIsAnOutputError) {
  TempDir dir;
  EXPECT_THROW(MeshStreamWriter w(dir.file("no/x.ply"), MeshFormat::ply_binary), OutputError);
}

}  // namespace
}  // namespace convect::core::test
