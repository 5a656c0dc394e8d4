// `convect-sample`: the scan simulator. Writes an area-weighted random sample of an analytic
// shape or of a mesh file, with noise and rotation, as a point file (.xyz, or .ply/.off/.obj),
// without holding the points: they are drawn in batches (SampleStream) and written as they come,
// or, sorted along an axis, go through the out-of-core sort that `convect --stream` uses.
#include <cctype>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <memory>
#include <new>
#include <stdexcept>
#include <string>
#include <vector>

#include "convect/core/error.hpp"
#include "convect/core/mesh_io.hpp"
#include "convect/core/mesh_stream_writer.hpp"
#include "convect/streaming/external_sort.hpp"
#include "arguments.hpp"
#include "progress_printer.hpp"
#include "shared_flags.hpp"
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
  --points N     number of points (default 100000, at most 2147483647)
  --noise F      Gaussian noise, standard deviation F times the bounding-box diagonal (default 0,
                 at most 1)
  --rotate       apply a random rotation (seeded)
  --seed S       random seed (default 1)
  --sort AXIS    write the points in the order a scanner sweeping x, y or z delivers them
                 (points at the same coordinate in the order drawn): sorted out of core,
                 in zstd-compressed runs in --tmp-dir, within --memory-limit
  --tmp-dir DIR  where to sort (default: the system's temporary folder); the files have no
                 name once open: none is left, however the run ends
  --memory-limit MB
                 memory for sorting: half for a sorted run, half to merge runs (default
                 1024); without --sort, memory does not depend on --points
  --reference-out FILE
                 (mesh SOURCE only) also write the source mesh turned by the rotation the
                 points received (unchanged without --rotate), .ply/.off/.obj: the true
                 surface of the scan, as a reference for convect-eval
  --quiet        no progress on stderr
  --help         this text
)";

/// The output's format from its extension (any case): .xyz, .ply (binary), .off or .obj.
core::MeshFormat point_format_for_path(const std::string& path) {
  std::string extension = std::filesystem::path(path).extension().string();
  for (char& c : extension) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (extension == ".xyz") return core::MeshFormat::xyz;
  if (extension == ".ply" || extension == ".off" || extension == ".obj") return core::mesh_format_for_path(path);
  throw core::OutputError(path, "unknown point file format (expected a .xyz, .ply, .off or .obj file name)");
}

/// `source`, reporting to `report` how many of `total` points it handed out, as stage `stage`.
streaming::PointSource counted(streaming::PointSource source, const char* stage, std::uint64_t total,
                               const core::ProgressCallback& report) {
  return [source = std::move(source), stage, total, &report, done = std::uint64_t{0}](
             std::vector<core::Vec3>& out, std::size_t max) mutable {
    const std::size_t n = source(out, max);
    done += n;
    if (n > 0) report({stage, done, total});
    return n;
  };
}

/// Writes the points `source` hands out (spooled out of memory until finished), then says so:
/// joining the spooled points into the file is the last, silent stage.
void write_points(const streaming::PointSource& source, core::MeshStreamWriter& writer, const std::string& output,
                  tools::ProgressPrinter& progress) {
  std::vector<core::Vec3> batch;
  while (source(batch, 1u << 16) > 0)
    for (const core::Vec3& p : batch) writer.add_vertex(p);
  progress.note("writing " + output);
  writer.finish();
}

}  // namespace

int main(int argc, char** argv) {
  try {
    tools::SampleOptions o;
    std::string source, output, reference_out, tmp_dir;
    std::uint64_t memory_limit_mb = 1024;
    int sort_axis = -1;
    bool quiet = false;
    tools::Arguments args(argc, argv);
    while (args.next()) {
      const std::string a = args.current();
      if (a == "--help") {
        std::fputs(kHelp, stdout);
        return 0;
      } else if (a == "--points") {
        o.points = args.whole_number(1, 2147483647, " (the most vertices the output files take)");
      } else if (a == "--noise") {
        o.noise = args.number(0);
        if (o.noise > 1) throw tools::UsageError("--noise must be at most 1 (a share of the bounding box's diagonal)");
      } else if (a == "--seed") {
        o.seed = args.whole_number(0, std::numeric_limits<std::uint64_t>::max());
      } else if (a == "--sort") {
        const std::string axis = args.value();
        if (axis != "x" && axis != "y" && axis != "z") throw tools::UsageError("--sort must be x, y or z");
        sort_axis = axis[0] - 'x';
      } else if (a == "--rotate") {
        o.random_rotation = true;
      } else if (a == "--reference-out") {
        reference_out = args.value();
      } else if (a == "--tmp-dir") {
        tmp_dir = args.value();
      } else if (a == "--memory-limit") {
        memory_limit_mb = args.whole_number(1, 1073741824, " MB");
      } else if (a == "--quiet") {
        quiet = true;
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
    std::error_code ec;
    if (!tmp_dir.empty() && !std::filesystem::is_directory(tmp_dir, ec))
      throw tools::UsageError("--tmp-dir " + tmp_dir + ": no such directory");
    if (sort_axis >= 0 && tmp_dir.empty()) tmp_dir = streaming::default_sort_folder();
    tools::check_paths(analytic ? std::string() : source, output, reference_out, "--reference-out");
    if (!reference_out.empty()) core::mesh_format_for_path(reference_out);
    // Before any work: an unknown extension, a missing folder.
    tools::check_output_folder(output);
    core::MeshStreamWriter writer(output, point_format_for_path(output));

    tools::ProgressPrinter progress(!quiet);
    const core::ProgressCallback report = [&](const core::Progress& p) { progress.report(p, "points"); };
    core::Mesh reference;
    std::unique_ptr<tools::SampleStream> sample;
    if (analytic) {
      sample = std::make_unique<tools::SampleStream>(source, o, report);
    } else {
      reference = core::read_mesh(source);
      sample = std::make_unique<tools::SampleStream>(reference, o, report);
      if (!reference_out.empty()) {
        core::Mesh turned = reference;
        for (core::Vec3& v : turned.vertices) v = sample->rotation()(v);
        for (core::Vec3& n : turned.normals) n = sample->rotation()(n);
        core::write_mesh(reference_out, turned, core::mesh_format_for_path(reference_out));
      }
    }
    const streaming::PointSource draw = [&](std::vector<core::Vec3>& out, std::size_t max) {
      return sample->next(out, max);
    };
    if (sort_axis < 0) {
      write_points(counted(draw, "write", o.points, report), writer, output, progress);
    } else {
      streaming::ExternalSort sorted(counted(draw, "sort", o.points, report), static_cast<streaming::Axis>(sort_axis),
                                     tmp_dir, memory_limit_mb << 20);
      std::vector<std::uint32_t> positions;
      const streaming::PointSource read_sorted = [&](std::vector<core::Vec3>& out, std::size_t max) {
        return sorted.read(out, positions, max);
      };
      write_points(counted(read_sorted, "write", o.points, report), writer, output, progress);
    }
    return 0;
  } catch (const tools::UsageError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "error: out of memory (with --sort, a lower --memory-limit needs less)\n");
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
}
