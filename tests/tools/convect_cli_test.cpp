// End-to-end tests of the `convect` executable: exit codes, error messages, no partial output,
// statistics, and output equal to the library's in-core reconstruction.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "convect/core/mesh_io.hpp"
#include "convect/core/reconstruct.hpp"
#include "core/io/io_test_support.hpp"
#include "tools_test_config.hpp"

namespace convect::test {
namespace {

using core::test::TempDir;

struct RunResult {
  int exit_code;
  std::string out;
  std::string err;
};

/// Runs `convect ARGS`, capturing stdout and stderr.
RunResult run_convect(const std::string& args, const TempDir& dir) {
  const std::string out = dir.file("stdout.txt"), err = dir.file("stderr.txt");
  const std::string command = std::string(CONVECT_BIN_DIR) + "/convect " + args + " >" + out + " 2>" + err;
  const int status = std::system(command.c_str());
  auto slurp = [](const std::string& p) {
    std::ifstream in(p);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  };
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(out), slurp(err)};
}

/// A noisy torus sample as an XYZ file.
std::string torus_xyz(const TempDir& dir, std::vector<core::Vec3>* points = nullptr) {
  std::ostringstream text;
  text.precision(17);
  std::vector<core::Vec3> pts;
  for (int i = 0; i < 40; ++i)
    for (int j = 0; j < 25; ++j) {
      const double a = 2 * M_PI * (i + 0.37 * (j % 3)) / 40, b = 2 * M_PI * (j + 0.21 * (i % 5)) / 25;
      pts.push_back({(1 + 0.4 * std::cos(b)) * std::cos(a), (1 + 0.4 * std::cos(b)) * std::sin(a), 0.4 * std::sin(b)});
      text << pts.back().x << ' ' << pts.back().y << ' ' << pts.back().z << '\n';
    }
  if (points) *points = pts;
  return dir.write("torus.xyz", text.str());
}

TEST(ConvectCli, HelpDocumentsEveryFlag) {
  TempDir dir;
  const RunResult r = run_convect("--help", dir);
  EXPECT_EQ(r.exit_code, 0);
  for (const char* flag : {"--raw", "--pocket-ratio", "--pocket-k", "--format", "--input-format", "--stats", "--quiet",
                           "--help", "--version"})
    EXPECT_NE(r.out.find(flag), std::string::npos) << flag;
}

TEST(ConvectCli, OutputEqualsInCoreReconstruction) {
  TempDir dir;
  std::vector<core::Vec3> points;
  const std::string in = torus_xyz(dir, &points);
  for (const char* flags : {"", "--raw --pocket-ratio 2.5"}) {
    const RunResult r = run_convect(in + " " + dir.file("out.ply") + " --quiet " + flags, dir);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_TRUE(r.err.empty()) << "--quiet printed: " << r.err;
    core::ReconstructionOptions o;
    if (std::string(flags).find("--raw") != std::string::npos) {
      o.mode = core::SurfaceMode::raw;
      o.pocket_ratio = 2.5;
    }
    const core::Reconstruction expected = core::reconstruct(points, o);
    const core::Mesh written = core::read_mesh(dir.file("out.ply"));
    EXPECT_EQ(written.vertices, expected.mesh.vertices);
    EXPECT_EQ(written.triangles, expected.mesh.triangles);
    EXPECT_GT(written.triangles.size(), 1000u);
  }
}

TEST(ConvectCli, FormatFlagChoosesTheOutputFormat) {
  TempDir dir;
  const std::string in = torus_xyz(dir);
  ASSERT_EQ(run_convect(in + " " + dir.file("out.mesh") + " --format off --quiet", dir).exit_code, 0);
  std::ifstream f(dir.file("out.mesh"));
  std::string header;
  f >> header;
  EXPECT_EQ(header, "OFF");
}

TEST(ConvectCli, StatsFileHoldsTheFigures) {
  TempDir dir;
  const std::string in = torus_xyz(dir);
  ASSERT_EQ(run_convect(in + " " + dir.file("out.obj") + " --quiet --stats " + dir.file("s.json"), dir).exit_code, 0);
  std::ifstream f(dir.file("s.json"));
  std::stringstream s;
  s << f.rdbuf();
  for (const char* key : {"\"points_read\": 1000", "\"duplicates_merged\": 0", "\"cells\"", "\"triangles\"",
                          "\"thin_facets\"", "\"components\"", "\"read\"", "\"delaunay\"", "\"convection\"", "\"write\"",
                          "\"peak_rss_bytes\""})
    EXPECT_NE(s.str().find(key), std::string::npos) << key << " in " << s.str();
}

TEST(ConvectCli, MissingInputIsAnErrorAndWritesNothing) {
  TempDir dir;
  const RunResult r = run_convect(dir.file("nope.xyz") + " " + dir.file("out.ply"), dir);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err.rfind("error: ", 0), 0u) << r.err;
  EXPECT_NE(r.err.find("nope.xyz"), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(dir.file("out.ply")));
}

TEST(ConvectCli, BadInputLeavesAnExistingOutputUntouched) {
  TempDir dir;
  const std::string in = dir.write("bad.xyz", "0 0 0\n1 0 0\n0 1 nan\n0 0 1\n");
  const std::string out = dir.write("out.ply", "previous result");
  const RunResult r = run_convect(in + " " + out, dir);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("bad.xyz: line 3"), std::string::npos) << r.err;
  std::ifstream f(out);
  std::string content((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  EXPECT_EQ(content, "previous result");
  // No temporary file is left beside it.
  EXPECT_EQ(dir.entries(), (std::vector<std::string>{"bad.xyz", "out.ply", "stderr.txt", "stdout.txt"}));
}

TEST(ConvectCli, CoplanarInputIsAClearError) {
  TempDir dir;
  const std::string in = dir.write("flat.xyz", "0 0 0\n1 0 0\n0 1 0\n1 1 0\n2 3 0\n");
  const RunResult r = run_convect(in + " " + dir.file("out.ply"), dir);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("fewer than 4 affinely independent points"), std::string::npos) << r.err;
}

TEST(ConvectCli, MissingOutputFolderIsReportedBeforeAnyWork) {
  TempDir dir;
  const RunResult r = run_convect(torus_xyz(dir) + " " + dir.file("no/such/out.ply"), dir);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("does not exist"), std::string::npos) << r.err;
}

TEST(ConvectCli, MalformedCommandLinesExitWithTwo) {
  TempDir dir;
  for (const char* args : {"", "a.xyz", "a.xyz b.ply --bogus", "a.xyz b.ply --pocket-ratio x",
                           "a.xyz b.ply --pocket-ratio -1", "a.xyz b.ply --pocket-k 0", "a.xyz b.ply --format stl"}) {
    const RunResult r = run_convect(args, dir);
    EXPECT_EQ(r.exit_code, 2) << args;
    EXPECT_EQ(r.err.rfind("error: ", 0), 0u) << args << ": " << r.err;
  }
}

TEST(ConvectCli, UnknownOutputExtensionIsAnError) {
  TempDir dir;
  const RunResult r = run_convect(torus_xyz(dir) + " " + dir.file("out.stl"), dir);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("out.stl"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace convect::test
