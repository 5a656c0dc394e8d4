// `convect-eval`: the quality figures of a reconstructed mesh, against a reference (see --help).
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "arguments.hpp"
#include "convect/core/error.hpp"
#include "convect/core/mesh_io.hpp"
#include "convect/core/mesh_quality.hpp"
#include "convect/core/point_reader.hpp"

namespace {

using namespace convect;

const char* kHelp = R"(usage: convect-eval OUTPUT [REFERENCE] [flags]

Prints the quality figures of the mesh OUTPUT: triangles, degenerate and duplicate triangles,
boundary and non-manifold edges, non-manifold vertices (more than one fan), components, Euler
characteristic, orientation consistency (two-triangle edges traversed in the same direction by
both), signed volume (positive: a closed mesh oriented outward). With REFERENCE (a mesh: .ply
with faces, .off, .obj; or a point set: .xyz, or a .ply without faces), also the one-sided
distances, mean / 95th percentile / max (and the sample point where the max is), from OUTPUT to
REFERENCE and from REFERENCE to OUTPUT, relative to the diagonal of REFERENCE's bounding box. A mesh is measured at its vertices and at
--samples area-weighted random points; a point set at its points. With a mesh REFERENCE, also
the triangles that differ (by exact vertex coordinates, orientation included): how far a
streamed result is from the in-core one.

flags:
  --samples N     random points per mesh surface (default 200000)
  --seed S        seed of the sampling (default 1)
  --json FILE     also write the figures as JSON
  --help          this text

Exit code 0 on success; 1 with "error: ..." for an unreadable file; 2 for a bad command line.
)";

struct Reference {
  core::Mesh mesh;  // no triangles: a point set (its vertices)
  bool is_mesh() const { return !mesh.triangles.empty(); }
};

Reference read_reference(const std::string& path) {
  const std::string ext = std::filesystem::path(path).extension().string();
  Reference r;
  if (ext == ".ply" || ext == ".off" || ext == ".obj") {
    r.mesh = core::read_mesh(path);
  } else {
    r.mesh.vertices = core::read_all_points(path).points;
  }
  if (r.mesh.vertices.empty()) throw core::InputError(path, "", "no points");
  return r;
}

double diagonal(const std::vector<core::Vec3>& v) {
  core::Vec3 lo = v[0], hi = v[0];
  for (const core::Vec3& p : v) {
    lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
    hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
  }
  return std::sqrt((hi.x - lo.x) * (hi.x - lo.x) + (hi.y - lo.y) * (hi.y - lo.y) + (hi.z - lo.z) * (hi.z - lo.z));
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> positional;
  std::size_t samples = 200000;
  std::uint64_t seed = 1;
  std::string json_path;
  try {
    tools::Arguments args(argc, argv);
    while (args.next()) {
      const std::string arg = args.current();
      if (arg == "--help" || arg == "-h") {
        std::fputs(kHelp, stdout);
        return 0;
      } else if (arg == "--samples") {
        samples = args.whole_number(0, 100000000);
      } else if (arg == "--seed") {
        seed = args.whole_number(0, std::numeric_limits<std::uint64_t>::max());
      } else if (arg == "--json") {
        json_path = args.value();
      } else if (arg.size() > 1 && arg[0] == '-') {
        throw tools::UsageError("unknown flag " + arg + " (see --help)");
      } else {
        positional.push_back(arg);
      }
    }
    if (positional.empty() || positional.size() > 2) throw tools::UsageError("expected OUTPUT [REFERENCE] (see --help)");
  } catch (const tools::UsageError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  }
  try {
    const core::Mesh mesh = core::read_mesh(positional[0]);
    const core::MeshQuality q = core::evaluate_mesh(mesh);
    std::ostringstream text, json;
    text << "triangles               " << q.triangles << "\nvertices                " << q.vertices
         << "\ndegenerate triangles    " << q.degenerate_triangles << "\nduplicate triangles     "
         << q.duplicate_triangles << "\nboundary edges          " << q.boundary_edges << "\nnon-manifold edges      "
         << q.non_manifold_edges << "\nnon-manifold vertices   " << q.non_manifold_vertices
         << "\ninconsistent edges      " << q.inconsistent_edges << "\ncomponents              " << q.components
         << "\neuler characteristic    " << q.euler_characteristic << "\nsigned volume           " << q.signed_volume
         << '\n';
    json << "{\n  \"triangles\": " << q.triangles << ",\n  \"vertices\": " << q.vertices
         << ",\n  \"degenerate_triangles\": " << q.degenerate_triangles << ",\n  \"duplicate_triangles\": "
         << q.duplicate_triangles << ",\n  \"boundary_edges\": " << q.boundary_edges << ",\n  \"non_manifold_edges\": "
         << q.non_manifold_edges << ",\n  \"non_manifold_vertices\": " << q.non_manifold_vertices
         << ",\n  \"inconsistent_edges\": " << q.inconsistent_edges << ",\n  \"components\": " << q.components
         << ",\n  \"euler_characteristic\": " << q.euler_characteristic << ",\n  \"signed_volume\": " << q.signed_volume;
    if (positional.size() == 2) {
      const Reference ref = read_reference(positional[1]);
      const double diag = diagonal(ref.mesh.vertices);
      if (!(diag > 0)) throw core::InputError(positional[1], "", "the reference's bounding box is a point");
      const std::vector<core::Vec3> from_output = core::sample_surface(mesh, samples, seed);
      const std::vector<core::Vec3> from_reference =
          ref.is_mesh() ? core::sample_surface(ref.mesh, samples, seed + 1) : ref.mesh.vertices;
      const core::DistanceStats to_ref = ref.is_mesh() ? core::distances_to_mesh(from_output, ref.mesh)
                                                       : core::distances_to_points(from_output, ref.mesh.vertices);
      const core::DistanceStats to_out = core::distances_to_mesh(from_reference, mesh);
      auto line = [&](const char* name, const core::DistanceStats& d) {
        char buf[256];
        std::snprintf(buf, sizeof buf,
                      "%-23s mean %.3g  p95 %.3g  max %.3g at (%.6g, %.6g, %.6g)  (of the diagonal, %llu samples)\n", name,
                      d.mean / diag, d.p95 / diag, d.max / diag, d.farthest.x, d.farthest.y, d.farthest.z,
                      static_cast<unsigned long long>(d.samples));
        text << buf;
        json << ",\n  \"" << name << "\": {\"mean\": " << d.mean / diag << ", \"p95\": " << d.p95 / diag
             << ", \"max\": " << d.max / diag << ", \"farthest\": [" << d.farthest.x << ", " << d.farthest.y << ", "
             << d.farthest.z << "], \"samples\": " << d.samples << "}";
      };
      text << "reference diagonal      " << diag << (ref.is_mesh() ? " (a mesh)" : " (a point set)") << '\n';
      line("output_to_reference", to_ref);
      line("reference_to_output", to_out);
      json << ",\n  \"reference_diagonal\": " << diag;
      if (ref.is_mesh()) {
        const std::uint64_t extra = core::triangles_not_in(mesh, ref.mesh), missing = core::triangles_not_in(ref.mesh, mesh);
        char buf[200];
        std::snprintf(buf, sizeof buf, "triangles differing     %llu not in REFERENCE, %llu of REFERENCE missing (%.4f%% of REFERENCE)\n",
                      static_cast<unsigned long long>(extra), static_cast<unsigned long long>(missing),
                      ref.mesh.triangles.empty() ? 0.0 : 100.0 * double(missing) / double(ref.mesh.triangles.size()));
        text << buf;
        json << ",\n  \"triangles_not_in_reference\": " << extra << ",\n  \"reference_triangles_missing\": " << missing;
      }
    }
    json << "\n}\n";
    std::fputs(text.str().c_str(), stdout);
    if (!json_path.empty()) {
      std::ofstream out(json_path, std::ios::trunc);
      out << json.str();
      out.close();
      if (!out) throw core::OutputError(json_path, "cannot write the JSON file");
    }
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
}
