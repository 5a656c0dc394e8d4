// `convect-bench`: on one surface sample, times CGAL's Delaunay_triangulation_3 construction
// alone and each stage of the convection engine, and their peak memory. Each measurement runs in
// its own forked process so that peak RSS figures do not mix. A benchmark prints figures; it
// asserts nothing.
#include <CGAL/Delaunay_triangulation_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <functional>
#include <string>

#include "convect/core/mesh_topology.hpp"
#include "convect/core/point_reader.hpp"
#include "convect/core/reconstruct.hpp"
#include "arguments.hpp"
#include "process_memory.hpp"
#include "surface_sampler.hpp"
#include "convect/core/stopwatch.hpp"

namespace {

using namespace convect;
using core::Clock;
using core::seconds_since;

const char* kHelp = R"(usage: convect-bench [flags]

Prints, for one point set, the time and peak memory of CGAL Delaunay_triangulation_3
construction alone and of each convection stage (single thread, file I/O excluded).

flags:
  --shape S          analytic shape to sample: sphere, torus, two-spheres, cube (default torus)
  --points N         sample size (default 1000000)
  --noise F          noise, fraction of the bounding-box diagonal (default 0)
  --input FILE       use the points of FILE instead of a sample
  --pocket-ratio A   also run with the density rule at ratio A (default 2.0; 0 skips)
  --help             this text
)";


/// Runs `work` in a child process; it prints its own row.
void in_child(const std::function<void()>& work) {
  std::fflush(stdout);
  const pid_t pid = fork();
  if (pid == 0) {
    work();
    std::fflush(stdout);
    _exit(0);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) std::printf("  (measurement process failed)\n");
}

void cgal_delaunay_alone(const std::vector<core::Vec3>& input) {
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  std::vector<K::Point_3> points;
  points.reserve(input.size());
  for (const core::Vec3& p : input) points.emplace_back(p.x, p.y, p.z);
  const auto t0 = Clock::now();
  CGAL::Delaunay_triangulation_3<K> dt(points.begin(), points.end());
  const double t = seconds_since(t0);
  std::printf("%-28s %9.3f s  %9s  %9s  %9s  %8.0f MB  cells %zu\n", "CGAL Delaunay alone", t, "-", "-", "-",
              double(tools::peak_rss_bytes()) / 1e6, dt.number_of_finite_cells());
}

void convect_run(const char* label, const std::vector<core::Vec3>& points, core::SurfaceMode mode, double ratio) {
  core::ReconstructionOptions o;
  o.mode = mode;
  o.pocket_ratio = ratio;
  const core::Reconstruction r = core::reconstruct(points, o);
  const auto& s = r.stats;
  const core::EdgeCounts edges = core::count_edges(r.mesh);
  std::printf("%-28s %9.3f s  %7.3f s  %7.3f s  %7.3f s  %8.0f MB  triangles %llu, thin %llu, boundary edges %llu, "
              "non-manifold edges %llu\n",
              label, s.delaunay_seconds + s.convection_seconds + s.extraction_seconds, s.delaunay_seconds,
              s.convection_seconds, s.extraction_seconds, double(tools::peak_rss_bytes()) / 1e6,
              static_cast<unsigned long long>(s.triangles), static_cast<unsigned long long>(s.thin_facets),
              static_cast<unsigned long long>(edges.boundary), static_cast<unsigned long long>(edges.non_manifold));
}

}  // namespace

int main(int argc, char** argv) {
  try {
    tools::SampleOptions sample;
    sample.points = 1000000;
    std::string shape = "torus", input;
    double ratio = 2.0;
    tools::Arguments args(argc, argv);
    while (args.next()) {
      const std::string a = args.current();
      if (a == "--help") {
        std::fputs(kHelp, stdout);
        return 0;
      } else if (a == "--shape") {
        shape = args.value();
      } else if (a == "--points") {
        sample.points = args.whole_number(5, 2147483647, " (the most vertices the output files take)");
      } else if (a == "--noise") {
        sample.noise = args.number(0);
      } else if (a == "--input") {
        input = args.value();
      } else if (a == "--pocket-ratio") {
        ratio = args.number(0);
      } else {
        throw tools::UsageError("unknown argument " + a + " (see --help)");
      }
    }
    const std::vector<core::Vec3> points =
        input.empty() ? tools::sample_shape(shape, sample) : core::read_all_points(input).points;
    std::printf("input: %s, %zu points; baseline RSS %.0f MB\n", input.empty() ? shape.c_str() : input.c_str(),
                points.size(), double(tools::peak_rss_bytes()) / 1e6);
    std::printf("%-28s %11s  %9s  %9s  %9s  %11s\n", "run", "total", "delaunay", "convect", "extract", "peak RSS");
    in_child([&] { cgal_delaunay_alone(points); });
    in_child([&] { convect_run("convect --raw", points, core::SurfaceMode::raw, 0); });
    if (ratio > 0) {
      const std::string label = "convect --raw --pocket " + std::to_string(ratio).substr(0, 4);
      in_child([&] { convect_run(label.c_str(), points, core::SurfaceMode::raw, ratio); });
    }
    in_child([&] { convect_run("convect (default)", points, core::SurfaceMode::surface, 0); });
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
}
