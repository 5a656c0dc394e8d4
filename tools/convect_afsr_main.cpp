// `convect-afsr`: the peer of issue 3's benchmark. Reconstructs a mesh from a point file with
// CGAL's advancing_front_surface_reconstruction (Cohen-Steiner and Da 2004), default parameters,
// reading and writing files as `convect` does (see --help).
#include <CGAL/Advancing_front_surface_reconstruction.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <array>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include "arguments.hpp"
#include "convect/core/error.hpp"
#include "convect/core/mesh_io.hpp"
#include "convect/core/point_reader.hpp"
#include "process_memory.hpp"
#include "convect/core/stopwatch.hpp"

namespace {

using namespace convect;
using core::Clock;
using core::seconds_since;
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;

const char* kHelp = R"(usage: convect-afsr INPUT OUTPUT [flags]

Reconstructs a triangle mesh from the points of INPUT with CGAL's advancing front surface
reconstruction (default parameters: radius_ratio_bound 5, beta 0.52), the peer `convect` is
measured against (tools/bench-quality.sh). The mesh's vertices are the input points, in file
order; points no triangle uses stay as isolated vertices.

INPUT   points: .ply (ascii or binary), .xyz/.pts/.txt (3 or 6 columns), .off, .obj (v lines)
OUTPUT  mesh: .ply (binary), .off, .obj; the file appears only when complete

flags:
  --stats FILE.json     write points, triangles, seconds per stage and peak memory
  --quiet               no summary on stderr
  --help                this text

Exit code 0 on success; 1 with "error: ..." on stderr when the input cannot be read or
reconstructed; 2 for a malformed command line.
)";

struct Options {
  std::string input, output, stats_path;
  bool quiet = false, help = false;
};

struct Timings {
  double read = 0, reconstruct = 0, write = 0, total = 0;
};


Options parse(int argc, char** argv) {
  Options o;
  std::vector<std::string> positional;
  tools::Arguments args(argc, argv);
  while (args.next()) {
    const std::string arg = args.current();
    if (arg == "--help" || arg == "-h") {
      o.help = true;
    } else if (arg == "--quiet" || arg == "-q") {
      o.quiet = true;
    } else if (arg == "--stats") {
      o.stats_path = args.value();
    } else if (arg.size() > 1 && arg[0] == '-') {
      throw tools::UsageError("unknown flag " + arg + " (see --help)");
    } else {
      positional.push_back(arg);
    }
  }
  if (o.help) return o;
  if (positional.size() != 2) throw tools::UsageError("expected INPUT and OUTPUT (see --help)");
  o.input = positional[0];
  o.output = positional[1];
  return o;
}

/// The triangles of the advancing front surface of `points`, as indices into `points`.
std::vector<core::Triangle> advancing_front(const std::vector<core::Vec3>& points) {
  std::vector<Kernel::Point_3> cgal_points;
  cgal_points.reserve(points.size());
  for (const core::Vec3& p : points) cgal_points.emplace_back(p.x, p.y, p.z);
  std::vector<std::array<std::size_t, 3>> facets;
  CGAL::advancing_front_surface_reconstruction(cgal_points.begin(), cgal_points.end(), std::back_inserter(facets));
  std::vector<core::Triangle> triangles;
  triangles.reserve(facets.size());
  for (const auto& f : facets)
    triangles.push_back({static_cast<std::uint32_t>(f[0]), static_cast<std::uint32_t>(f[1]),
                         static_cast<std::uint32_t>(f[2])});
  return triangles;
}

void write_stats(const Options& o, const core::Mesh& mesh, const Timings& t) {
  std::ostringstream j;
  j.precision(6);
  j << "{\n"
    << "  \"input\": \"" << o.input << "\",\n"
    << "  \"output\": \"" << o.output << "\",\n"
    << "  \"method\": \"advancing_front\",\n"
    << "  \"points\": " << mesh.vertices.size() << ",\n"
    << "  \"triangles\": " << mesh.triangles.size() << ",\n"
    << "  \"seconds\": {\"read\": " << t.read << ", \"reconstruct\": " << t.reconstruct << ", \"write\": " << t.write
    << ", \"total\": " << t.total << "},\n"
    << "  \"peak_rss_bytes\": " << tools::peak_rss_bytes() << "\n"
    << "}\n";
  std::ofstream out(o.stats_path, std::ios::trunc);
  out << j.str();
  out.close();
  if (!out) throw core::OutputError(o.stats_path, "cannot write the statistics file");
}

int run(const Options& o) {
  const auto start = Clock::now();
  const core::MeshFormat format = core::mesh_format_for_path(o.output);
  Timings t;
  core::Mesh mesh;
  auto t0 = Clock::now();
  mesh.vertices = core::read_all_points(o.input).points;
  t.read = seconds_since(t0);
  if (mesh.vertices.size() > UINT32_MAX) throw core::InputError(o.input, "", "more than 2^32 - 1 points");

  t0 = Clock::now();
  mesh.triangles = advancing_front(mesh.vertices);
  t.reconstruct = seconds_since(t0);

  t0 = Clock::now();
  core::write_mesh(o.output, mesh, format);
  t.write = seconds_since(t0);
  t.total = seconds_since(start);
  if (!o.stats_path.empty()) write_stats(o, mesh, t);
  if (!o.quiet)
    std::fprintf(stderr, "%s: %zu points -> %zu triangles (advancing front), %.2f s\n", o.output.c_str(),
                 mesh.vertices.size(), mesh.triangles.size(), t.total);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Options options;
  try {
    options = parse(argc, argv);
  } catch (const tools::UsageError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  }
  if (options.help) {
    std::fputs(kHelp, stdout);
    return 0;
  }
  return tools::run_reporting_errors([&] { return run(options); });
}
