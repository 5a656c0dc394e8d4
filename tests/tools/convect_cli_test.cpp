// End-to-end tests of the `convect` executable: exit codes, error messages, no partial output,
// statistics, and output equal to the library's in-core reconstruction.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <array>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <map>
#include <numeric>
#include <set>
#include <stdexcept>
#include <sstream>

#include "convect/core/mesh_io.hpp"
#include "convect/core/mesh_quality.hpp"
#include "convect/core/point_reader.hpp"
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

/// The whole content of the file at `path` ("" when it cannot be read).
std::string file_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Runs the tool `name` of build/bin with ARGS, capturing stdout and stderr.
RunResult run_tool(const std::string& name, const std::string& args, const TempDir& dir) {
  const std::string out = dir.file("stdout.txt"), err = dir.file("stderr.txt");
  const std::string command = std::string(CONVECT_BIN_DIR) + "/" + name + " " + args + " >" + out + " 2>" + err;
  const int status = std::system(command.c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, file_text(out), file_text(err)};
}

RunResult run_convect(const std::string& args, const TempDir& dir) { return run_tool("convect", args, dir); }

/// A scan of the shared mesh `model` by convect-sample (`flags` as it takes them), in `dir`.
std::string sampled_scan(const TempDir& dir, const std::string& name, const std::string& model, const std::string& flags) {
  const std::string scan = dir.file(name);
  const RunResult r = run_tool("convect-sample", std::string(CONVECT_DATASETS_DIR) + "/" + model + " " + scan + " " + flags, dir);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return scan;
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

TEST(ConvectCli, WarnsOfNoiseThickerThanTheSampling) {
  // sphere_20k's noise (5% of the radius) is about as thick as its sample spacing: with every
  // point kept (--min-spacing 0), warned, with the --min-spacing to try, and measured in the
  // statistics, in-core and streamed; the kitten's is not.
  TempDir dir;
  const std::string datasets = std::string(CONVECT_DATASETS_DIR) + "/";
  RunResult r = run_convect(datasets + "sphere_20k.xyz " + dir.file("o.ply") + " --quiet --min-spacing 0 --stats " +
                                dir.file("s.json"),
                            dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("warning: the noise looks thicker than half the sample spacing"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("try --min-spacing 0.0"), std::string::npos) << r.err;
  EXPECT_NE(file_text(dir.file("s.json")).find("\"noise\": {\"deviation\": 0.02"), std::string::npos);
  EXPECT_NE(file_text(dir.file("s.json")).find("\"points_dropped\": 0,"), std::string::npos);
  // Streamed, measured on the first 20,000 samples (here in slices of 5,000).
  r = run_convect(datasets + "sphere_20k.xyz " + dir.file("o.ply") + " --quiet --min-spacing 0 --stream --slice-points 5000",
                  dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("warning: the noise looks thicker than half the sample spacing"), std::string::npos) << r.err;
  for (const char* flags : {"", " --min-spacing 0"}) {
    r = run_convect(datasets + "kitten.xyz " + dir.file("o.ply") + " --quiet" + flags, dir);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(r.err.find("noise"), std::string::npos) << r.err;
  }
}

TEST(ConvectCli, HelpDocumentsEveryFlag) {
  TempDir dir;
  const RunResult r = run_convect("--help", dir);
  EXPECT_EQ(r.exit_code, 0);
  for (const char* flag : {"--raw", "--pocket-ratio", "--pocket-k", "--format", "--input-format", "--stats", "--quiet",
                           "--help", "--version", "--stream", "--slice-points", "--slice-thickness", "--axis", "--bbox",
                           "--tmp-dir", "--memory-limit", "--evict", "--no-refinement", "--no-face-scaffolding", "--exact", "--max-lag", "--horizon-depth", "--min-spacing", "--bubble-cells", "--nested", "--open",
                           "--closed", "--plug-tunnels", "--smooth", "--no-huge-pages"})
    EXPECT_NE(r.out.find(flag), std::string::npos) << flag;
}

TEST(ConvectCli, OutputEqualsInCoreReconstruction) {
  TempDir dir;
  std::vector<core::Vec3> points;
  const std::string in = torus_xyz(dir, &points);
  // Huge pages or not (the heap's layout), the same mesh.
  for (const char* flags : {"", "--raw --pocket-ratio 2.5", "--no-huge-pages"}) {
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

TEST(ConvectCli, OpenSheetIsKeptByDefaultAndWithOpenAndWarnedOfWithClosed) {
  TempDir dir;
  std::ostringstream text;
  text.precision(17);
  std::vector<core::Vec3> points;
  for (int i = 0; i < 30; ++i)
    for (int j = 0; j < 30; ++j) {  // a wavy sheet over a jittered grid
      const double x = (i + 0.3 * ((j * 7) % 5) / 5.0) / 30, y = (j + 0.3 * ((i * 3) % 7) / 7.0) / 30;
      points.push_back({x, y, 0.05 * std::sin(3 * x) * std::cos(2 * y)});
      text << points.back().x << ' ' << points.back().y << ' ' << points.back().z << '\n';
    }
  const std::string in = dir.write("sheet.xyz", text.str());
  const RunResult closed = run_convect(in + " " + dir.file("closed.ply") + " --closed", dir);
  ASSERT_EQ(closed.exit_code, 0) << closed.err;
  EXPECT_NE(closed.err.find("warning: "), std::string::npos) << closed.err;
  EXPECT_NE(closed.err.find("--open"), std::string::npos) << closed.err;
  EXPECT_NE(run_convect(in + " " + dir.file("both.ply") + " --closed --open", dir).exit_code, 0);
  const RunResult automatic = run_convect(in + " " + dir.file("auto.ply") + " --quiet", dir);
  ASSERT_EQ(automatic.exit_code, 0) << automatic.err;
  const RunResult open = run_convect(in + " " + dir.file("open.ply") + " --open --quiet", dir);
  ASSERT_EQ(open.exit_code, 0) << open.err;
  EXPECT_TRUE(open.err.empty()) << open.err;
  core::ReconstructionOptions o;
  o.thin_parts = core::ThinParts::convect;
  const core::Reconstruction expected = core::reconstruct(points, o);
  const core::Mesh written = core::read_mesh(dir.file("open.ply"));
  EXPECT_EQ(written.triangles, expected.mesh.triangles);
  EXPECT_GT(written.triangles.size(), 1000u);
  EXPECT_EQ(core::read_mesh(dir.file("auto.ply")).triangles, written.triangles);  // one large sheet
  // Streamed, the sheet is written at the end of the stream: the same triangles.
  const RunResult streamed = run_convect(in + " " + dir.file("stream.ply") + " --open --stream --axis x --slice-points 100 --quiet", dir);
  ASSERT_EQ(streamed.exit_code, 0) << streamed.err;
  const core::Mesh stream_mesh = core::read_mesh(dir.file("stream.ply"));
  EXPECT_EQ(stream_mesh.triangles.size(), written.triangles.size());
  EXPECT_EQ(core::triangles_not_in(stream_mesh, written), 0u);
}

TEST(ConvectCli, ANoisyOpenScanStreamsAsInCore) {
  // The 100k shark scan with noise of 0.05% of the diagonal: its torn sheets hold parts that
  // cannot be oriented, whose orientation must not depend on the order the stream brings their
  // facets in (core::orient_sheets). Exact stream and in-core: the same triangles, oriented alike.
  TempDir dir;
  const std::string scan =
      sampled_scan(dir, "scan.ply", "mech-holes-shark.off", "--points 100000 --noise 0.0005 --rotate --seed 3");
  ASSERT_EQ(run_convect(scan + " " + dir.file("in.ply") + " --open --quiet", dir).exit_code, 0);
  ASSERT_EQ(run_convect(scan + " " + dir.file("st.ply") + " --open --stream --exact --slice-points 5000 --quiet", dir)
                .exit_code,
            0);
  const core::Mesh in_core = core::read_mesh(dir.file("in.ply")), streamed = core::read_mesh(dir.file("st.ply"));
  EXPECT_GT(in_core.triangles.size(), 150000u);
  EXPECT_EQ(core::triangles_not_in(streamed, in_core), 0u);
  EXPECT_EQ(core::triangles_not_in(in_core, streamed), 0u);
}

TEST(ConvectCli, PluggingANoiseTunnelRemovesAHandle) {
  // A 30k triceratops scan with noise of 0.2% of the diagonal: one thin facet spans the mouth of a
  // tunnel thinner than the sampling (tunnel_plugs.hpp). Written on both sides it closes the
  // tunnel: two more triangles and an Euler characteristic higher by two per plug, still closed
  // and manifold, with as many components.
  TempDir dir;
  const std::string scan = sampled_scan(dir, "scan.xyz", "triceratops.off", "--points 30000 --noise 0.002 --seed 3");
  // Denoised (the default at this noise) the scan has no such tunnel: the points stay as sampled.
  ASSERT_EQ(run_convect(scan + " " + dir.file("a.ply") + " --quiet --denoise 0", dir).exit_code, 0);
  ASSERT_EQ(
      run_convect(scan + " " + dir.file("b.ply") + " --quiet --denoise 0 --plug-tunnels --stats " + dir.file("s.json"), dir)
          .exit_code,
      0);
  const std::string s = file_text(dir.file("s.json"));
  const std::size_t at = s.find("\"tunnel_plugs\": ");
  ASSERT_NE(at, std::string::npos);
  const long plugs = std::stol(s.substr(at + 16));
  ASSERT_GE(plugs, 1);
  const core::MeshQuality without = core::evaluate_mesh(core::read_mesh(dir.file("a.ply")));
  const core::MeshQuality with = core::evaluate_mesh(core::read_mesh(dir.file("b.ply")));
  EXPECT_EQ(with.triangles, without.triangles + 2 * plugs);
  EXPECT_EQ(with.euler_characteristic, without.euler_characteristic + 2 * plugs);
  EXPECT_EQ(with.components, without.components);
  EXPECT_EQ(with.boundary_edges, 0u);
  EXPECT_EQ(with.non_manifold_edges, 0u);
  EXPECT_EQ(with.non_manifold_vertices, 0u);
  EXPECT_EQ(with.inconsistent_edges, 0u);
  EXPECT_EQ(with.duplicate_triangles, 0u);
}

TEST(ConvectCli, SmoothingMovesTheVerticesOfTheSameTriangles) {
  // sphere_20k (thinned by default, its noise about a sample spacing thick): smoothed by default
  // as with --smooth 24, which keeps the triangles and the topology of --smooth 0 and brings the
  // vertices closer to the sphere the samples' middle lies on, said in the statistics.
  TempDir dir;
  const std::string in = std::string(CONVECT_DATASETS_DIR) + "/sphere_20k.xyz ";
  ASSERT_EQ(run_convect(in + dir.file("a.ply") + " --quiet --smooth 0", dir).exit_code, 0);
  ASSERT_EQ(run_convect(in + dir.file("d.ply") + " --quiet", dir).exit_code, 0);
  const RunResult r = run_convect(in + dir.file("b.ply") + " --quiet --smooth 24 --stats " + dir.file("s.json"), dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const core::Mesh a = core::read_mesh(dir.file("a.ply")), b = core::read_mesh(dir.file("b.ply"));
  ASSERT_EQ(a.triangles, b.triangles);
  EXPECT_EQ(b.vertices, core::read_mesh(dir.file("d.ply")).vertices);
  const std::string s = file_text(dir.file("s.json"));
  EXPECT_NE(s.find("\"smooth\": 24,"), std::string::npos) << s;
  EXPECT_EQ(s.find("\"smoothed_vertices\": 0,"), std::string::npos) << s;
  // The sphere's center and radius from the samples: their mean and mean distance to it.
  const core::PointBatch points = core::read_all_points(in.substr(0, in.size() - 1));
  core::Vec3 center;
  for (const core::Vec3& p : points.points) center = core::add(center, p);
  center = core::scale(center, 1.0 / points.points.size());
  double radius = 0;
  for (const core::Vec3& p : points.points) radius += core::norm(core::sub(p, center));
  radius /= points.points.size();
  auto off = [&](const core::Mesh& m) {
    double sum = 0;
    for (const core::Vec3& v : m.vertices) sum += std::abs(core::norm(core::sub(v, center)) - radius);
    return sum / m.vertices.size();
  };
  EXPECT_LT(off(b), 0.8 * off(a));
  const core::MeshQuality qa = core::evaluate_mesh(a), qb = core::evaluate_mesh(b);
  EXPECT_EQ(qb.euler_characteristic, qa.euler_characteristic);
  EXPECT_EQ(qb.boundary_edges, 0u);
  EXPECT_EQ(qb.inconsistent_edges, 0u);
  EXPECT_GT(qb.signed_volume, 0);
}

TEST(ConvectCli, FormatFlagChoosesTheOutputFormat) {
  TempDir dir;
  const std::string in = torus_xyz(dir);
  // The default mode writes vertex normals: OFF with normals is NOFF; raw mode writes none.
  ASSERT_EQ(run_convect(in + " " + dir.file("out.mesh") + " --format off --quiet", dir).exit_code, 0);
  std::ifstream f(dir.file("out.mesh"));
  std::string header;
  f >> header;
  EXPECT_EQ(header, "NOFF");
  ASSERT_EQ(run_convect(in + " " + dir.file("raw.mesh") + " --format off --raw --quiet", dir).exit_code, 0);
  std::ifstream raw(dir.file("raw.mesh"));
  raw >> header;
  EXPECT_EQ(header, "OFF");
}

TEST(ConvectCli, StatsFileHoldsTheFigures) {
  TempDir dir;
  const std::string in = torus_xyz(dir);
  ASSERT_EQ(run_convect(in + " " + dir.file("out.obj") + " --quiet --stats " + dir.file("s.json"), dir).exit_code, 0);
  const std::string s = file_text(dir.file("s.json"));
  for (const char* key : {"\"points_read\": 1000", "\"duplicates_merged\": 0", "\"cells\"", "\"triangles\"",
                          "\"thin_facets\"", "\"components\"", "\"read\"", "\"delaunay\"", "\"convection\"", "\"write\"",
                          "\"peak_rss_bytes\""})
    EXPECT_NE(s.find(key), std::string::npos) << key << " in " << s;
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
  EXPECT_EQ(file_text(out), "previous result");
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
                           "a.xyz b.ply --pocket-ratio -1", "a.xyz b.ply --pocket-k 0", "a.xyz b.ply --format stl",
                           "a.xyz b.ply --bubble-cells -1", "a.xyz b.ply --bubble-cells 2.5",
                           "a.xyz b.ply --nested --raw",
                           "a.xyz b.ply --open --raw", "a.xyz b.ply --plug-tunnels --stream",
                           "a.xyz b.ply --plug-tunnels --raw", "a.xyz b.ply --plug-tunnels --open",
                           "a.xyz b.ply --smooth 2", "a.xyz b.ply --smooth 65", "a.xyz b.ply --smooth 2.5",
                           "a.xyz b.ply --smooth x",
                           "a.xyz b.ply --smooth 24 --raw"}) {
    const RunResult r = run_convect(args, dir);
    EXPECT_EQ(r.exit_code, 2) << args;
    EXPECT_EQ(r.err.rfind("error: ", 0), 0u) << args << ": " << r.err;
  }
}

TEST(ConvectCli, NothingIsWrittenOverTheInputOrANonRegularFile) {
  // Each refused before any work, exit 2, naming the file; the input and the others untouched.
  TempDir dir;
  const std::string in = torus_xyz(dir), original = file_text(in);
  const std::string out = dir.file("out.ply");
  std::filesystem::create_directory(dir.file("folder"));
  std::filesystem::create_symlink(in, dir.file("link.ply"));
  const std::vector<std::pair<std::string, std::string>> cases = {
      {in + " " + in, "is the input file"},
      {in + " " + dir.file("link.ply"), "is the input file"},
      {in + " " + in + " --stream", "is the input file"},
      {in + " " + dir.file("folder") + " --format ply", "is not a regular file"},
      {in + " " + out + " --stats " + in, "is the input file"},
      {in + " " + out + " --stats " + out, "is the output file"},
      {in + " " + out + " --stats " + dir.file("folder"), "is not a regular file"},
      {in + " " + out + " --stats " + dir.file("no/s.json"), "no such directory"},
      {in + " " + out + " --stream --tmp-dir " + dir.file("no"), "--tmp-dir"},
      {in + " " + out + " --stream --slice-points 1e20", "--slice-points must be at most"},
      {in + " " + out + " --stream --memory-limit 17592186044416", "--memory-limit must be at most"}};
  for (const auto& [args, message] : cases) {
    const RunResult r = run_convect(args + " --quiet", dir);
    EXPECT_EQ(r.exit_code, 2) << args;
    EXPECT_NE(r.err.find(message), std::string::npos) << args << ": " << r.err;
  }
  EXPECT_EQ(file_text(in), original);
  EXPECT_FALSE(std::filesystem::exists(out));
  EXPECT_FALSE(std::filesystem::exists(dir.file("no")));
  EXPECT_TRUE(std::filesystem::is_directory(dir.file("folder")));
}

TEST(ConvectSample, MalformedCommandLinesExitWithTwo) {
  TempDir dir;
  for (const std::string& args : {std::string("sphere"), "sphere " + dir.file("s.xyz") + " --points 0",
                                  "sphere " + dir.file("s.xyz") + " --sort w", "sphere " + dir.file("s.xyz") + " --bogus",
                                  "sphere " + dir.file("s.xyz") + " --points 1e20", "sphere " + dir.file("s.xyz") + " --points 2.5",
                                  "sphere " + dir.file("s.xyz") + " --seed 1e300", "sphere " + dir.file("s.xyz") + " --seed 1.5",
                                  "sphere " + dir.file("s.xyz") + " --noise 2"}) {
    const RunResult r = run_tool("convect-sample", args, dir);
    EXPECT_EQ(r.exit_code, 2) << args;
    EXPECT_EQ(r.err.rfind("error: ", 0), 0u) << args << ": " << r.err;
  }
  EXPECT_FALSE(std::filesystem::exists(dir.file("s.xyz")));
}

TEST(ConvectSample, SortedOutputIsTheStableSortOfTheUnsortedOne) {
  // --sort goes through the out-of-core sort: 1 MB holds 16,384 points per run, so 60,000 make
  // four runs. Points at the same coordinate keep the order drawn (the cube has many at x = 1).
  TempDir dir;
  const std::string flags = " --points 60000 --seed 4 --quiet";
  ASSERT_EQ(run_tool("convect-sample", "cube " + dir.file("drawn.ply") + flags, dir).exit_code, 0);
  const RunResult r = run_tool("convect-sample", "cube " + dir.file("sorted.xyz") + flags + " --sort x --memory-limit 1 --tmp-dir " + dir.file("."), dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::vector<core::Vec3> expected = core::read_all_points(dir.file("drawn.ply")).points;
  ASSERT_EQ(expected.size(), 60000u);
  std::stable_sort(expected.begin(), expected.end(), [](const core::Vec3& a, const core::Vec3& b) { return a.x < b.x; });
  EXPECT_EQ(core::read_all_points(dir.file("sorted.xyz")).points, expected);
  // Nothing left of the sort, nor of the spooled output.
  EXPECT_EQ(dir.entries(), (std::vector<std::string>{"drawn.ply", "sorted.xyz", "stderr.txt", "stdout.txt"}));

  const RunResult missing = run_tool("convect-sample", "cube " + dir.file("x.xyz") + " --sort x --tmp-dir " + dir.file("no"), dir);
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find("--tmp-dir"), std::string::npos) << missing.err;
}

TEST(ConvectSample, NothingIsWrittenOverTheSourceAndBadOutputsFailBeforeAnyWork) {
  TempDir dir;
  const std::string mesh = dir.write("m.off", "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n");
  const std::string original = file_text(mesh);
  const std::vector<std::pair<std::string, std::string>> cases{
      {mesh + " " + mesh, "OUTPUT " + mesh + " is the input file"},
      {mesh + " " + dir.file("p.ply") + " --reference-out " + mesh, "--reference-out " + mesh + " is the input file"},
      {mesh + " " + dir.file("p.ply") + " --reference-out " + dir.file("p.ply"), "is the output file"},
      {mesh + " " + dir.file("p.ply") + " --reference-out " + dir.file("no/r.ply"), "no such directory"},
      {"sphere " + dir.file("."), "exists and is not a regular file"}};
  for (const auto& [args, message] : cases) {
    const RunResult r = run_tool("convect-sample", args + " --quiet", dir);
    EXPECT_EQ(r.exit_code, 2) << args;
    EXPECT_NE(r.err.find(message), std::string::npos) << args << ": " << r.err;
  }
  // Found before the sample is drawn (a large --points would be drawn twice).
  for (const auto& [output, message] : std::vector<std::pair<std::string, std::string>>{
           {dir.file("p.stl"), "unknown point file format"}, {dir.file("no/p.ply"), "does not exist"}}) {
    const RunResult r = run_tool("convect-sample", "sphere " + output + " --points 2000000000 --quiet", dir);
    EXPECT_EQ(r.exit_code, 1) << output;
    EXPECT_NE(r.err.find(output + ": "), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(message), std::string::npos) << r.err;
  }
  // Two spellings of a file still to be made, relative to the working folder.
  const std::filesystem::path cwd = std::filesystem::current_path();
  std::filesystem::current_path(dir.file("."));
  const RunResult relative = run_tool("convect-sample", "m.off p.ply --reference-out ./p.ply --quiet", dir);
  std::filesystem::current_path(cwd);
  EXPECT_EQ(relative.exit_code, 2);
  EXPECT_NE(relative.err.find("--reference-out ./p.ply is the output file"), std::string::npos) << relative.err;
  EXPECT_EQ(file_text(mesh), original);
  EXPECT_EQ(dir.entries(), (std::vector<std::string>{"m.off", "stderr.txt", "stdout.txt"}));
}

TEST(ConvectCliStream, ASliceThinnerThanTheCoordinatesPrecisionIsAnError) {
  // Thinner than the coordinates' rounding, the slices would stop advancing: an error, not a
  // stream of empty slices that never ends.
  TempDir dir;
  const RunResult r = run_convect(torus_xyz(dir) + " " + dir.file("out.ply") + " --quiet --stream --slice-thickness 1e-17", dir);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("slice thickness 1e-17 is below the precision of the coordinates"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir.file("out.ply")));
}

TEST(ConvectEval, AJsonFileThatCannotBeWrittenIsAnError) {
  TempDir dir;
  const std::string mesh = dir.file("m.ply");
  ASSERT_EQ(run_convect(torus_xyz(dir) + " " + mesh + " --quiet", dir).exit_code, 0);
  RunResult r = run_tool("convect-eval", mesh + " --json " + dir.file("no/x.json"), dir);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("no/x.json: cannot write the JSON file"), std::string::npos) << r.err;
  r = run_tool("convect-eval", mesh + " " + mesh + " --samples 1e12", dir);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--samples must be at most"), std::string::npos) << r.err;
}

TEST(ConvectCli, UnknownOutputExtensionIsAnError) {
  TempDir dir;
  const RunResult r = run_convect(torus_xyz(dir) + " " + dir.file("out.stl"), dir);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("out.stl"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace convect::test

namespace convect::test {
namespace {

/// The triangles of a mesh file by coordinates, each rotated to start at its smallest vertex.
std::multiset<std::array<std::array<double, 3>, 3>> triangles_of(const std::string& path) {
  const core::Mesh m = core::read_mesh(path);
  std::multiset<std::array<std::array<double, 3>, 3>> out;
  for (const auto& t : m.triangles) {
    std::array<std::array<double, 3>, 3> c;
    for (int k = 0; k < 3; ++k) c[k] = {m.vertices[t[k]].x, m.vertices[t[k]].y, m.vertices[t[k]].z};
    std::rotate(c.begin(), std::min_element(c.begin(), c.end()), c.end());
    out.insert(c);
  }
  return out;
}

/// The torus sample sorted along z, as a scanner sweeping z would deliver it.
std::string sorted_torus_xyz(const TempDir& dir) {
  std::vector<core::Vec3> points;
  torus_xyz(dir, &points);
  std::sort(points.begin(), points.end(), [](const core::Vec3& a, const core::Vec3& b) { return a.z < b.z; });
  std::ostringstream text;
  text.precision(17);
  for (const auto& p : points) text << p.x << ' ' << p.y << ' ' << p.z << '\n';
  return dir.write("sorted.xyz", text.str());
}

TEST(ConvectCliStream, StreamedOutputEqualsInCore) {
  TempDir dir;
  const std::string in = sorted_torus_xyz(dir);
  // Reconstruction flags, then slicing flags.
  const std::vector<std::pair<std::string, std::string>> runs = {
      {"", "--slice-points 37"}, {"--raw", "--slice-thickness 0.05"}, {"", "--slice-points 37 --evict"},
      {"--pocket-ratio 2", "--slice-points 100"}};
  for (const auto& [flags, slicing] : runs) {
    ASSERT_EQ(run_convect(in + " " + dir.file("core.ply") + " --quiet " + flags, dir).exit_code, 0);
    const RunResult r = run_convect(in + " " + dir.file("stream.ply") + " --quiet --stream --exact " + flags + " " + slicing +
                                        " --stats " + dir.file("s.json"), dir);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(triangles_of(dir.file("stream.ply")), triangles_of(dir.file("core.ply"))) << flags << " " << slicing;
  }
  const std::string s = file_text(dir.file("s.json"));
  EXPECT_NE(s.find("\"slices\": 11"), std::string::npos) << s;  // 1000 points by 100, and finish
}

TEST(ConvectCliStream, ThinsByDefaultWhereTheNoiseIsThick) {
  // sphere_20k: by default (as with --min-spacing auto) thinned to twice the measured deviation,
  // said so, in-core as streamed (the same points), closed with the sphere's Euler
  // characteristic (its full sampling gives 0), and no warning left; --raw keeps every point;
  // the kitten: nothing dropped, the output of --min-spacing 0.
  TempDir dir;
  const std::string datasets = std::string(CONVECT_DATASETS_DIR) + "/";
  RunResult r = run_convect(datasets + "sphere_20k.xyz " + dir.file("core.ply") + " --stats " + dir.file("s.json"), dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("points thinned to --min-spacing 0.0"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("warning"), std::string::npos) << r.err;
  const std::string s = file_text(dir.file("s.json"));
  EXPECT_EQ(s.find("\"min_spacing\": 0,"), std::string::npos) << s;
  EXPECT_NE(s.find("\"min_spacing_auto\": true,"), std::string::npos) << s;
  EXPECT_EQ(s.find("\"points_dropped\": 0,"), std::string::npos) << s;
  const core::MeshQuality q = core::evaluate_mesh(core::read_mesh(dir.file("core.ply")));
  EXPECT_EQ(q.boundary_edges, 0u);
  EXPECT_EQ(q.euler_characteristic, 2);
  for (const char* flags : {" --stream --exact", " --stream --exact --slice-points 700", " --min-spacing auto"}) {
    r = run_convect(datasets + "sphere_20k.xyz " + dir.file("other.ply") + " --quiet" + flags, dir);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(triangles_of(dir.file("other.ply")), triangles_of(dir.file("core.ply"))) << flags;
  }
  r = run_convect(datasets + "sphere_20k.xyz " + dir.file("raw.ply") + " --quiet --raw --stats " + dir.file("r.json"), dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(file_text(dir.file("r.json")).find("\"points_dropped\": 0,"), std::string::npos);
  ASSERT_EQ(run_convect(datasets + "kitten.xyz " + dir.file("auto.ply") + " --quiet", dir).exit_code, 0);
  ASSERT_EQ(run_convect(datasets + "kitten.xyz " + dir.file("all.ply") + " --quiet --min-spacing 0", dir).exit_code, 0);
  EXPECT_EQ(triangles_of(dir.file("auto.ply")), triangles_of(dir.file("all.ply")));
}

TEST(ConvectCliStream, DenoisingMendsANoisyOpenSheet) {
  // The shark (a surface with holes) at 0.2% noise, 20,000 points: the noise band, a fifth of
  // the spacing, tears the sheet into tens of pieces; --denoise 24 moves every point onto its
  // neighbours' plane first and the sheet comes out whole (but for two 3-triangle fans the
  // manifold split cuts off where the sheet, facing outward, touches itself), in-core as streamed
  // (the same triangles in the exact regime, whatever the slicing).
  TempDir dir;
  const std::string scan = sampled_scan(dir, "shark.ply", "mech-holes-shark.off", "--points 20000 --noise 0.002 --seed 3");
  ASSERT_EQ(run_convect(scan + " " + dir.file("plain.ply") + " --quiet --denoise 0", dir).exit_code, 0);
  RunResult r = run_convect(scan + " " + dir.file("core.ply") + " --quiet --denoise 24 --stats " + dir.file("s.json"), dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const core::MeshQuality plain = core::evaluate_mesh(core::read_mesh(dir.file("plain.ply")));
  const core::MeshQuality denoised = core::evaluate_mesh(core::read_mesh(dir.file("core.ply")));
  EXPECT_GT(plain.components, 20u);
  EXPECT_LE(denoised.components, 3u);
  EXPECT_GT(denoised.signed_volume, 0);  // outward: the sheet nearly closes (core::faces_forward)
  EXPECT_LT(3 * denoised.boundary_edges, plain.boundary_edges);
  EXPECT_EQ(denoised.non_manifold_edges, 0u);
  EXPECT_EQ(denoised.non_manifold_vertices, 0u);
  EXPECT_NE(file_text(dir.file("s.json")).find("\"points_dropped\": 0,"), std::string::npos);
  for (const char* flags : {" --stream --exact", " --stream --exact --slice-points 700 --axis x"}) {
    r = run_convect(scan + " " + dir.file("stream.ply") + " --quiet --denoise 24" + flags, dir);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const std::string in_core = std::string(flags).find("--axis x") == std::string::npos ? "core.ply" : "core_x.ply";
    if (in_core == "core_x.ply") {  // the planes' radius is measured on the first points along the axis
      ASSERT_EQ(run_convect(scan + " " + dir.file(in_core) + " --quiet --denoise 24 --axis x", dir).exit_code, 0);
    }
    EXPECT_EQ(triangles_of(dir.file("stream.ply")), triangles_of(dir.file(in_core))) << flags;
  }
  // The noise, a fifth of the spacing, is in the range the default denoises: it says so and
  // writes the same triangles as --denoise 24, streamed too.
  r = run_convect(scan + " " + dir.file("default.ply") + " --stats " + dir.file("d.json"), dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("points denoised onto the planes of their 24 nearest"), std::string::npos) << r.err;
  EXPECT_NE(file_text(dir.file("d.json")).find("\"denoise\": 24,"), std::string::npos);
  EXPECT_EQ(triangles_of(dir.file("default.ply")), triangles_of(dir.file("core.ply")));
  ASSERT_EQ(run_convect(scan + " " + dir.file("default_stream.ply") + " --quiet --stream --exact", dir).exit_code, 0);
  EXPECT_EQ(triangles_of(dir.file("default_stream.ply")), triangles_of(dir.file("core.ply")));
  r = run_convect(scan + " " + dir.file("bad.ply") + " --denoise 2", dir);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--denoise must be"), std::string::npos) << r.err;
}

/// The mesh's vertices with their normals, as a multiset (the stream numbers them otherwise).
std::multiset<std::array<double, 6>> vertices_of(const std::string& path) {
  const core::Mesh m = core::read_mesh(path);
  std::multiset<std::array<double, 6>> out;
  for (std::size_t v = 0; v < m.vertices.size(); ++v) {
    const core::Vec3 n = m.normals.empty() ? core::Vec3{} : m.normals[v];
    out.insert({m.vertices[v].x, m.vertices[v].y, m.vertices[v].z, n.x, n.y, n.z});
  }
  return out;
}

TEST(ConvectCliStream, SmoothingStreamsAsInCore) {
  // sphere_20k (thinned by default) with --smooth 24: the stream writes the same triangles at
  // the same positions with the same normals as in-core, in either regime and slicing, and
  // smooths as many vertices.
  TempDir dir;
  const std::string in = std::string(CONVECT_DATASETS_DIR) + "/sphere_20k.xyz ";
  ASSERT_EQ(run_convect(in + dir.file("core.ply") + " --quiet --smooth 24 --stats " + dir.file("c.json"), dir).exit_code, 0);
  ASSERT_EQ(run_convect(in + dir.file("plain.ply") + " --quiet --smooth 0", dir).exit_code, 0);
  ASSERT_NE(vertices_of(dir.file("core.ply")), vertices_of(dir.file("plain.ply")));
  auto smoothed = [&](const std::string& json) {
    const std::string s = file_text(json);
    const std::size_t at = s.find("\"smoothed_vertices\": ");
    return at == std::string::npos ? -1L : std::stol(s.substr(at + 21));
  };
  ASSERT_GT(smoothed(dir.file("c.json")), 1000);
  for (const char* flags : {" --stream --exact", " --stream --exact --slice-points 700", " --stream --slice-points 3000"}) {
    const RunResult r =
        run_convect(in + dir.file("stream.ply") + " --quiet --smooth 24 --stats " + dir.file("s.json") + flags, dir);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(triangles_of(dir.file("stream.ply")), triangles_of(dir.file("core.ply"))) << flags;
    EXPECT_EQ(vertices_of(dir.file("stream.ply")), vertices_of(dir.file("core.ply"))) << flags;
    EXPECT_EQ(smoothed(dir.file("s.json")), smoothed(dir.file("c.json"))) << flags;
  }
  // A scan sorted along x, streamed in thin slices: the writer forgets samples behind the
  // engine's floor (it holds fewer than were kept) and still places every vertex as in-core.
  // (Not denoised, which is the default at this noise: thinned, as --denoise 0 has it.)
  const std::string scan = sampled_scan(dir, "t.ply", "triceratops.off", "--points 40000 --noise 0.003 --seed 3 --sort x");
  ASSERT_EQ(run_convect(scan + " " + dir.file("tc.ply") + " --quiet --denoise 0 --axis x --stats " + dir.file("tc.json"), dir)
                .exit_code,
            0);
  ASSERT_EQ(run_convect(scan + " " + dir.file("ts.ply") +
                            " --quiet --denoise 0 --axis x --stream --exact --slice-points 1000 --stats " + dir.file("ts.json"),
                        dir)
                .exit_code,
            0);
  EXPECT_EQ(triangles_of(dir.file("ts.ply")), triangles_of(dir.file("tc.ply")));
  EXPECT_EQ(vertices_of(dir.file("ts.ply")), vertices_of(dir.file("tc.ply")));
  const std::string ts = file_text(dir.file("ts.json"));
  auto number = [&](const std::string& key) { return std::stol(ts.substr(ts.find("\"" + key + "\": ") + key.size() + 4)); };
  EXPECT_GT(number("smoothed_vertices"), 5000);
  EXPECT_LT(number("smoothing_max_samples"), number("points_read") - number("points_dropped"));
  // Points not thinned leave nothing to measure the planes' radius by.
  const RunResult r = run_convect(std::string(CONVECT_DATASETS_DIR) + "/kitten.xyz " + dir.file("k.ply") + " --smooth 24", dir);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("needs the points thinned"), std::string::npos) << r.err;
}

TEST(ConvectCliStream, MinSpacingKeepsTheSamePointsInCore) {
  // In-core, --min-spacing keeps the points the stream keeps (taken along the axis): the same
  // triangles as the exact stream, on the unsorted file (sorted out of core) and the sorted one;
  // the statistics count the points dropped.
  TempDir dir;
  for (const std::string& in : {torus_xyz(dir), sorted_torus_xyz(dir)}) {
    ASSERT_EQ(run_convect(in + " " + dir.file("core.ply") + " --quiet --min-spacing 0.12 --stats " + dir.file("c.json"), dir)
                  .exit_code,
              0);
    const RunResult r = run_convect(
        in + " " + dir.file("stream.ply") + " --quiet --stream --exact --slice-points 100 --min-spacing 0.12", dir);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto triangles = triangles_of(dir.file("core.ply"));
    EXPECT_GT(triangles.size(), 100u);
    EXPECT_EQ(triangles_of(dir.file("stream.ply")), triangles) << in;
    const std::string s = file_text(dir.file("c.json"));
    const std::size_t at = s.find("\"points_dropped\": ");
    ASSERT_NE(at, std::string::npos) << s;
    EXPECT_GT(std::stol(s.substr(at + 18)), 250) << s;
    EXPECT_NE(s.find("\"points_read\": 1000,"), std::string::npos) << s;
  }
}

TEST(ConvectCliStream, NestedSpheresStreamAsInCore) {
  // `--nested` streamed: the exact regime gives the in-core passes' triangles, the bounded one
  // two closed surfaces, the inner facing the cavity.
  TempDir dir;
  const RunResult sample =
      run_tool("convect-sample", "two-spheres " + dir.file("scan.ply") + " --points 6000 --seed 3 --sort x", dir);
  ASSERT_EQ(sample.exit_code, 0) << sample.err;
  const std::string scan = dir.file("scan.ply");
  ASSERT_EQ(run_convect(scan + " " + dir.file("in.ply") + " --nested --quiet", dir).exit_code, 0);
  RunResult r = run_convect(scan + " " + dir.file("exact.ply") + " --nested --stream --exact --axis x --slice-points 500 --quiet", dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(triangles_of(dir.file("exact.ply")), triangles_of(dir.file("in.ply")));
  r = run_convect(scan + " " + dir.file("bounded.ply") + " --nested --stream --axis x --slice-points 500 --quiet --stats " +
                      dir.file("s.json"), dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const core::MeshQuality q = core::evaluate_mesh(core::read_mesh(dir.file("bounded.ply")));
  EXPECT_EQ(q.components, 2u);
  EXPECT_EQ(q.euler_characteristic, 4);
  EXPECT_EQ(q.boundary_edges, 0u);
  EXPECT_EQ(q.non_manifold_edges, 0u);
  EXPECT_LT(q.signed_volume, core::evaluate_mesh(core::read_mesh(dir.file("in.ply"))).signed_volume * 1.01);
  EXPECT_NE(file_text(dir.file("s.json")).find("\"nested_passes\": 1,"), std::string::npos);
}

TEST(ConvectCliStream, RegimeIsBoundedByDefaultAndReported) {
  TempDir dir;
  const std::string in = sorted_torus_xyz(dir);
  for (const auto& [flags, expected] : std::vector<std::pair<std::string, std::string>>{
           {"", "\"regime\": \"bounded\",\n  \"max_lag\": 2,\n  \"horizon_depth\": 0.002,\n  \"sample_spacing\": 0."},
           {"--max-lag 5 --horizon-depth 0.005", "\"regime\": \"bounded\",\n  \"max_lag\": 5,\n  \"horizon_depth\": 0.005,"},
           {"--exact", "\"regime\": \"exact\",\n  \"max_lag\": 0,"}}) {
    const RunResult r = run_convect(in + " " + dir.file("o.ply") + " --quiet --stream --slice-points 50 " + flags +
                                        " --stats " + dir.file("s.json"), dir);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const std::string s = file_text(dir.file("s.json"));
    EXPECT_NE(s.find(expected), std::string::npos) << flags << ":\n" << s;
  }
}

/// The figure `key` of a --stats file.
long stat_of(const std::string& stats_path, const std::string& key) {
  const std::string s = file_text(stats_path);
  const std::size_t at = s.find("\"" + key + "\": ");
  if (at == std::string::npos) throw std::runtime_error("no " + key + " in " + stats_path);
  return std::stol(s.substr(at + key.size() + 4));
}

/// The components of `m` (triangles joined across shared vertices) that are closed tetrahedra:
/// four triangles on four vertices, every edge of two of them.
std::size_t closed_tetrahedra(const core::Mesh& m) {
  std::vector<std::uint32_t> parent(m.vertices.size());
  std::iota(parent.begin(), parent.end(), 0u);
  auto find = [&](std::uint32_t v) {
    while (parent[v] != v) v = parent[v] = parent[parent[v]];
    return v;
  };
  for (const core::Triangle& t : m.triangles)
    for (int k = 1; k < 3; ++k) parent[find(t[k])] = find(t[0]);
  std::map<std::uint32_t, std::vector<core::Triangle>> components;
  for (const core::Triangle& t : m.triangles) components[find(t[0])].push_back(t);
  std::size_t count = 0;
  for (const auto& [root, triangles] : components) {
    if (triangles.size() != 4) continue;
    std::map<std::pair<std::uint32_t, std::uint32_t>, int> edges;
    for (const core::Triangle& t : triangles)
      for (int k = 0; k < 3; ++k) ++edges[std::minmax(t[k], t[(k + 1) % 3])];
    count += edges.size() == 6 && std::all_of(edges.begin(), edges.end(), [](const auto& e) { return e.second == 2; });
  }
  return count;
}

TEST(ConvectCliStream, TheBoundedStreamDropsTheBubblesInCoreDrops) {
  // The shark at 0.05% noise, 20,000 points sorted along x, streamed in slices of 1,000: a
  // one-cell bubble in the sheet next to a cell beyond the bounded regime's horizon waits for it
  // as in-core would (taken as no bubble, 45 such cells came out as closed tetrahedra beside the
  // sheet, 69 components against in-core's 4).
  TempDir dir;
  const std::string scan =
      sampled_scan(dir, "shark.ply", "mech-holes-shark.off", "--points 20000 --noise 0.0005 --rotate --seed 3 --sort x");
  RunResult r = run_convect(scan + " " + dir.file("core.ply") + " --quiet --axis x --stats " + dir.file("core.json"), dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = run_convect(scan + " " + dir.file("stream.ply") + " --quiet --stream --axis x --slice-points 1000 --stats " +
                      dir.file("stream.json"),
                  dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const long in_core_bubbles = stat_of(dir.file("core.json"), "bubble_triangles");
  EXPECT_GT(in_core_bubbles, 400);
  EXPECT_EQ(stat_of(dir.file("stream.json"), "bubble_triangles"), in_core_bubbles);
  EXPECT_EQ(closed_tetrahedra(core::read_mesh(dir.file("core.ply"))), 0u);
  const core::Mesh streamed = core::read_mesh(dir.file("stream.ply"));
  EXPECT_EQ(closed_tetrahedra(streamed), 0u);
  const core::MeshQuality q = core::evaluate_mesh(streamed);
  EXPECT_EQ(q.non_manifold_edges, 0u);
  EXPECT_LT(q.components, 30u);
}

TEST(ConvectCliStream, TheBoundedStreamTurnsASheetWrittenInPartsAsInCore) {
  // The shark at 0.05% noise (another rotation than above) streamed in slices of 1,000 along x:
  // the bounded regime writes its one sheet in parts, the first facing the way that part alone
  // would (inward here). Once the sheet is complete the writer turns it as in-core
  // turns the whole (outward, as it nearly closes: core::faces_forward), so the oriented
  // triangles differ from in-core's only as much as the triangles themselves (0.5% here; all of
  // them, turned the other way, without the turn).
  TempDir dir;
  const std::string scan =
      sampled_scan(dir, "shark.ply", "mech-holes-shark.off", "--points 20000 --noise 0.0005 --rotate --seed 2 --sort x");
  ASSERT_EQ(run_convect(scan + " " + dir.file("core.ply") + " --quiet --axis x", dir).exit_code, 0);
  const RunResult r = run_convect(
      scan + " " + dir.file("stream.ply") + " --quiet --stream --axis x --slice-points 1000 --stats " + dir.file("s.json"), dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_GT(stat_of(dir.file("s.json"), "sheet_parts"), 5);
  EXPECT_EQ(stat_of(dir.file("s.json"), "turned_sheets"), 1);
  const auto in_core = triangles_of(dir.file("core.ply")), streamed = triangles_of(dir.file("stream.ply"));
  std::vector<std::array<std::array<double, 3>, 3>> differing;
  std::set_symmetric_difference(in_core.begin(), in_core.end(), streamed.begin(), streamed.end(), std::back_inserter(differing));
  EXPECT_LT(differing.size(), in_core.size() / 100);
  const core::MeshQuality q = core::evaluate_mesh(core::read_mesh(dir.file("stream.ply")));
  EXPECT_GT(q.signed_volume, 0);
  EXPECT_GT(core::evaluate_mesh(core::read_mesh(dir.file("core.ply"))).signed_volume, 0);
  EXPECT_EQ(q.inconsistent_edges, 0u);
  EXPECT_EQ(q.non_manifold_edges, 0u);
}

TEST(ConvectCliStream, MinSpacingDropsPointsCloserThanItToAKeptOne) {
  TempDir dir;
  const std::string in = sorted_torus_xyz(dir);
  const double spacing = 0.12;
  const RunResult r = run_convect(in + " " + dir.file("o.ply") + " --quiet --raw --stream --slice-points 100 --min-spacing " +
                                      std::to_string(spacing) + " --stats " + dir.file("s.json"), dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::vector<core::Vec3> input;
  torus_xyz(dir, &input);
  const core::Mesh out = core::read_mesh(dir.file("o.ply"));
  // Every output vertex is an input point, and no two are closer than the spacing (raw mode: the
  // default mode's manifold split would add copies).
  std::set<std::array<double, 3>> points;
  for (const core::Vec3& p : input) points.insert({p.x, p.y, p.z});
  for (std::size_t i = 0; i < out.vertices.size(); ++i) {
    const core::Vec3& p = out.vertices[i];
    ASSERT_TRUE(points.count({p.x, p.y, p.z}));
    for (std::size_t j = 0; j < i; ++j) ASSERT_GE(core::norm(core::sub(p, out.vertices[j])), spacing);
  }
  const long dropped = stat_of(dir.file("s.json"), "points_dropped");
  EXPECT_GT(dropped, static_cast<long>(input.size() / 4));
  EXPECT_LE(out.vertices.size(), input.size() - static_cast<std::size_t>(dropped));
  EXPECT_GT(out.triangles.size(), 0u);
}

TEST(ConvectCliStream, UnsortedInputIsSortedOutOfCoreAndEqualsInCore) {
  TempDir dir;
  const std::string in = torus_xyz(dir);  // not sorted along z
  ASSERT_EQ(run_convect(in + " " + dir.file("core.ply") + " --quiet --raw", dir).exit_code, 0);
  std::filesystem::create_directories(dir.file("tmp"));
  const RunResult r = run_convect(in + " " + dir.file("stream.ply") + " --quiet --raw --stream --exact --slice-points 50" +
                                      " --memory-limit 1 --tmp-dir " + dir.file("tmp") + " --stats " + dir.file("s.json"),
                                  dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(triangles_of(dir.file("stream.ply")), triangles_of(dir.file("core.ply")));
  EXPECT_TRUE(std::filesystem::is_empty(dir.file("tmp")));
}

TEST(ConvectCliStream, AKilledStreamLeavesNoTemporaryFile) {
  // An unsorted scan, sorted out of core in four runs, then streamed in thin slices: killed
  // (SIGKILL, no cleanup possible) once the output's spool files are open, while the runs are
  // too, it leaves nothing beside the input, in the output's folder or the sort's.
  if (!std::filesystem::is_directory("/proc/self/fd")) GTEST_SKIP() << "needs /proc to see the open files";
  TempDir dir;
  const RunResult sample = run_tool("convect-sample", "sphere " + dir.file("in.ply") + " --points 60000 --seed 1", dir);
  ASSERT_EQ(sample.exit_code, 0) << sample.err;
  std::filesystem::create_directories(dir.file("tmp"));
  const std::string script =
      std::string(CONVECT_BIN_DIR) + "/convect " + dir.file("in.ply") + " " + dir.file("out.ply") +
      " --stream --axis x --slice-points 100 --memory-limit 1 --tmp-dir " + dir.file("tmp") + " --quiet & pid=$!\n"
      "seen=no\n"
      "for i in $(seq 1 4000); do\n"
      "  fds=$(ls -l /proc/$pid/fd 2>/dev/null)\n"
      "  if echo \"$fds\" | grep -q 'out.ply.triangles.tmp-.*(deleted)' && echo \"$fds\" | grep -q 'tmp/convect-sort-.*(deleted)'; then seen=yes; break; fi\n"
      "  sleep 0.005\n"
      "done\n"
      "kill -9 $pid\n"
      "wait $pid\n"
      "echo $seen > " + dir.file("seen.txt") + "\n";
  dir.write("kill.sh", script);
  ASSERT_NE(std::system(("sh " + dir.file("kill.sh") + " 2>/dev/null").c_str()), -1);
  EXPECT_EQ(file_text(dir.file("seen.txt")), "yes\n");
  EXPECT_EQ(dir.entries(), (std::vector<std::string>{"in.ply", "kill.sh", "seen.txt", "stderr.txt", "stdout.txt", "tmp"}));
  EXPECT_TRUE(std::filesystem::is_empty(dir.file("tmp")));
}

TEST(ConvectCliStream, UnsortedInputWithABoxIsRefusedWithThePoint) {
  TempDir dir;
  const std::string in = dir.write("u.xyz", "0 0 0\n1 0 1\n0 1 0.5\n0 0 2\n");
  const RunResult r = run_convect(in + " " + dir.file("o.ply") + " --stream --slice-points 1 --bbox 0,0,0,1,1,2", dir);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("u.xyz: point 2: not sorted along z: 0.5 follows 1"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir.file("o.ply")));
}

TEST(ConvectCliStream, PointOutsideTheGivenBoxIsNamed) {
  TempDir dir;
  const RunResult r = run_convect(sorted_torus_xyz(dir) + " " + dir.file("o.ply") + " --stream --bbox -2,-2,-2,2,2,0.3", dir);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("lies outside the bounding box"), std::string::npos) << r.err;
  EXPECT_EQ(dir.entries(), (std::vector<std::string>{"sorted.xyz", "stderr.txt", "stdout.txt", "torus.xyz"}));
}

TEST(ConvectCliStream, StatsTellTheSortAndWhatHeldThePeak) {
  TempDir dir;
  const RunResult r = run_convect(torus_xyz(dir) + " " + dir.file("o.ply") + " --quiet --stream --stats " +
                                      dir.file("s.json"), dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string s = file_text(dir.file("s.json"));
  EXPECT_NE(s.find("\"sorted_runs\": 1"), std::string::npos) << s;  // in memory: one run
  auto figure = [&](const std::string& key) -> std::uint64_t {
    const std::size_t at = s.find("\"" + key + "\": ");
    return at == std::string::npos ? ~std::uint64_t{0} : std::stoull(s.substr(at + key.size() + 4));
  };
  // peak_band.held_by, as tools/bench-bounded.sh reads it: the three add up to unretired.
  const std::uint64_t unretired = figure("unretired");
  ASSERT_NE(unretired, ~std::uint64_t{0}) << s;
  EXPECT_GT(unretired, 0u);
  EXPECT_EQ(figure("cell_not_final") + figure("cell_unswept") + figure("facet_undecided"), unretired) << s;
  EXPECT_LE(figure("of_them_scaffolding"), figure("cell_not_final")) << s;
  EXPECT_LE(figure("of_them_behind_horizon"), figure("cell_not_final")) << s;
  const std::uint64_t both = figure("of_them_scaffolding_behind_horizon");
  EXPECT_LE(both, figure("of_them_scaffolding")) << s;
  EXPECT_LE(both, figure("of_them_behind_horizon")) << s;
  EXPECT_GE(both + figure("cell_not_final"), figure("of_them_scaffolding") + figure("of_them_behind_horizon")) << s;
  EXPECT_NE(figure("scaffolding"), ~std::uint64_t{0}) << s;
}

TEST(ConvectCliStream, BadStreamFlagsExitWithTwo) {
  TempDir dir;
  for (const char* args : {"a b --stream --axis w", "a b --slice-points 0", "a b --slice-thickness -1", "a b --bbox 1,2,3",
                           "a b --stream --max-lag 0", "a b --stream --max-lag 1.5", "a b --min-spacing x",
                           "a b --horizon-depth 0.01", "a b --stream --horizon-depth 1.5",
                           "a b --stream --horizon-depth -1", "a b --stream --exact --horizon-depth 0.01",
                           "a b --no-refinement", "a b --stream --exact --no-refinement",
                           "a b --no-face-scaffolding", "a b --stream --exact --no-face-scaffolding",
                           "a b --stream --min-spacing -1",
                           "a b --bbox 1,1,1,0,0,0", "a b --bbox 0,0,0,1,1,1"})
    EXPECT_EQ(run_convect(args, dir).exit_code, 2) << args;
}

TEST(ConvectEval, ReportsTheFiguresOfAKnownMesh) {
  // The unit corner tetrahedron, oriented outward, against itself: closed, genus 0, volume 1/6,
  // at distance 0 both ways.
  TempDir dir;
  core::Mesh tet;
  tet.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  tet.triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  core::write_mesh(dir.file("tet.ply"), tet, core::MeshFormat::ply_binary);
  core::write_mesh(dir.file("ref.off"), tet, core::MeshFormat::off);
  const RunResult r = run_tool("convect-eval", dir.file("tet.ply") + " " + dir.file("ref.off") + " --samples 2000 --json " + dir.file("q.json"), dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* line : {"triangles               4\n", "boundary edges          0\n", "non-manifold edges      0\n",
                           "non-manifold vertices   0\n", "inconsistent edges      0\n", "components              1\n",
                           "euler characteristic    2\n", "signed volume           0.166667\n"})
    EXPECT_NE(r.out.find(line), std::string::npos) << line << " not in:\n" << r.out;
  const std::string q = file_text(dir.file("q.json"));
  EXPECT_NE(q.find("\"euler_characteristic\": 2"), std::string::npos) << q;
  for (const char* key : {"\"output_to_reference\"", "\"reference_to_output\""}) {
    const std::size_t at = q.find("\"max\": ", q.find(key));
    ASSERT_NE(at, std::string::npos) << key << " in " << q;
    EXPECT_LT(std::stod(q.substr(at + 7)), 1e-12) << key;  // rounding only
  }
}

TEST(ConvectEval, BadInputAndUsage) {
  TempDir dir;
  EXPECT_EQ(run_tool("convect-eval", dir.file("missing.ply"), dir).exit_code, 1);
  EXPECT_EQ(run_tool("convect-eval", "", dir).exit_code, 2);
  EXPECT_EQ(run_tool("convect-eval", "a.ply --bogus", dir).exit_code, 2);
  const RunResult help = run_tool("convect-eval", "--help", dir);
  EXPECT_EQ(help.exit_code, 0);
  for (const char* flag : {"--samples", "--seed", "--json"}) EXPECT_NE(help.out.find(flag), std::string::npos) << flag;
}

}  // namespace
}  // namespace convect::test
