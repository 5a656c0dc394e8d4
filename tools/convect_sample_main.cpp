// `convect-sample`: the scan simulator. Writes an area-weighted random sample of an analytic
// shape or of a mesh file, with noise and rotation, as a point file (.xyz, or .ply/.off/.obj).
#include <algorithm>
#include <charconv>
#include <cstdio>
#include <fstream>
#include <new>
#include <stdexcept>
#include <string>

#include "convect/core/error.hpp"
#include "convect/core/mesh_io.hpp"
#include "arguments.hpp"
#include "surface_sampler.hpp"

namespace {

using namespace convect;

const char* kHelp = R"(usage: convect-sample SOURCE OUTPUT [flags]

Writes a seeded random sample of a surface, as a scanner would see it.

SOURCE  an analytic shape: sphere, torus, two-spheres, cube, terrain (open); or a mesh file
        (.ply, .off, .obj)
        sampled area-weighted over its triangles
OUTPUT  .xyz (text), .ply (binary), .off or .obj; written to a temporary file, then renamed

flags:
  --points N     number of points (default 100000)
  --noise F      Gaussian noise, standard deviation F times the bounding-box diagonal (default 0)
  --rotate       apply a random rotation (seeded)
  --seed S       random seed (default 1)
  --sort AXIS    write the points in the order a scanner sweeping x, y or z delivers them
  --reference-out FILE
                 (mesh SOURCE only) also write the source mesh turned by the rotation the
                 points received (unchanged without --rotate), .ply/.off/.obj: the true
                 surface of the scan, as a reference for convect-eval
  --help         this text
)";

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

void write_xyz(const std::string& path, const std::vector<core::Vec3>& points) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    char line[128];
    for (const core::Vec3& p : points) {
      char* end = line;
      for (double c : {p.x, p.y, p.z}) {
        end = std::to_chars(end, line + sizeof line, c).ptr;
        *end++ = ' ';
      }
      end[-1] = '\n';
      out.write(line, end - line);
    }
    out.close();
    if (!out) {
      std::remove(tmp.c_str());
      throw core::OutputError(path, "cannot write");
    }
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw core::OutputError(path, "cannot rename the temporary file into place");
  }
}

}  // namespace

int main(int argc, char** argv) {
  try {
    tools::SampleOptions o;
    std::string source, output, reference_out;
    int sort_axis = -1;
    tools::Arguments args(argc, argv);
    while (args.next()) {
      const std::string a = args.current();
      if (a == "--help") {
        std::fputs(kHelp, stdout);
        return 0;
      } else if (a == "--points") {
        o.points = static_cast<std::uint64_t>(args.number(1));
      } else if (a == "--noise") {
        o.noise = args.number(0);
      } else if (a == "--seed") {
        o.seed = static_cast<std::uint64_t>(args.number(0));
      } else if (a == "--sort") {
        const std::string axis = args.value();
        if (axis != "x" && axis != "y" && axis != "z") throw tools::UsageError("--sort must be x, y or z");
        sort_axis = axis[0] - 'x';
      } else if (a == "--rotate") {
        o.random_rotation = true;
      } else if (a == "--reference-out") {
        reference_out = args.value();
      } else if (a.size() > 1 && a[0] == '-') {
        throw tools::UsageError("unknown flag " + a + " (see --help)");
      } else if (source.empty()) {
        source = a;
      } else if (output.empty()) {
        output = a;
      } else {
        throw tools::UsageError("unexpected argument " + a);
      }
    }
    if (output.empty()) throw tools::UsageError("expected SOURCE and OUTPUT (see --help)");
    bool analytic = false;
    for (const std::string& s : tools::analytic_shapes()) analytic = analytic || s == source;
    if (analytic && !reference_out.empty()) throw tools::UsageError("--reference-out needs a mesh file as SOURCE");
    core::Mesh cloud;
    if (analytic) {
      cloud.vertices = tools::sample_shape(source, o);
    } else {
      core::Mesh reference = core::read_mesh(source);
      tools::Rotation rotation;
      cloud.vertices = tools::sample_mesh(reference, o, &rotation);
      if (!reference_out.empty()) {
        for (core::Vec3& v : reference.vertices) v = rotation(v);
        for (core::Vec3& n : reference.normals) n = rotation(n);
        core::write_mesh(reference_out, reference, core::mesh_format_for_path(reference_out));
      }
    }
    if (sort_axis >= 0)
      std::stable_sort(cloud.vertices.begin(), cloud.vertices.end(), [sort_axis](const core::Vec3& p, const core::Vec3& q) {
        return (sort_axis == 0 ? p.x : sort_axis == 1 ? p.y : p.z) < (sort_axis == 0 ? q.x : sort_axis == 1 ? q.y : q.z);
      });
    if (ends_with(output, ".xyz"))
      write_xyz(output, cloud.vertices);
    else
      core::write_mesh(output, cloud, core::mesh_format_for_path(output));
    return 0;
  } catch (const tools::UsageError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "error: out of memory (the points are held in memory, 24 bytes each)\n");
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
}
