#include "cli_options.hpp"

#include <cmath>
#include <vector>

namespace convect::tools {
namespace {

std::optional<core::PointFormat> parse_point_format(const std::string& name) {
  if (name == "ply") return core::PointFormat::ply;
  if (name == "xyz") return core::PointFormat::xyz;
  if (name == "off") return core::PointFormat::off;
  if (name == "obj") return core::PointFormat::obj;
  return std::nullopt;
}

/// "xmin,ymin,zmin,xmax,ymax,zmax".
streaming::Box parse_box(const std::string& text) {
  double v[6];
  std::size_t at = 0;
  for (int i = 0; i < 6; ++i) {
    const std::size_t comma = i < 5 ? text.find(',', at) : text.size();
    if (comma == std::string::npos) throw UsageError("--bbox expects xmin,ymin,zmin,xmax,ymax,zmax");
    v[i] = parse_number("--bbox", text.substr(at, comma - at));
    at = comma + 1;
  }
  if (v[0] > v[3] || v[1] > v[4] || v[2] > v[5]) throw UsageError("--bbox: a minimum exceeds its maximum");
  return {{v[0], v[1], v[2]}, {v[3], v[4], v[5]}};
}

}  // namespace

std::string help_text() {
  return R"(usage: convect INPUT OUTPUT [flags]

Reconstructs a triangle mesh from the points of INPUT by geometric convection (Chaine 2003):
an oriented surface starting on the convex hull shrinks inside the 3D Delaunay triangulation of
the points until its facets satisfy the oriented Gabriel property.

INPUT   points: .ply (ascii or binary), .xyz/.pts/.txt (3 or 6 columns), .off, .obj (v lines)
OUTPUT  mesh: .ply (binary, default), .off, .obj; the file appears only when complete

flags:
  --raw                 write the raw convection result exactly as defined (surface facets and
                        thin facets; see README "Raw mode"); default: the surface without its
                        thin facets
  --pocket-ratio A      density rule of paper section 3.5: a facet whose diametral radius exceeds
                        A times the smallest rho of its vertices is opened too; 0 (default)
                        disables it
  --pocket-k K          rho(v) is the distance from v to its K-th nearest other point (default 4)
  --format F            output format: ply (binary), ply-ascii, off, obj (default: from OUTPUT's
                        extension)
  --input-format F      input format: ply, xyz, off, obj (default: from INPUT's extension/content)
  --stats FILE.json     write machine-readable figures (counts, time per stage, peak memory)

streaming (paper 001; exact regime: the output equals the in-core one triangle for triangle):
  --stream              reconstruct slice by slice along the sweep axis, writing patches as
                        they become certain; an INPUT not sorted along the axis is first
                        sorted out of core (zstd-compressed runs in --tmp-dir)
  --slice-points N      points per slice (default 50000)
  --slice-thickness T   slices are bands of thickness T along the axis instead
  --axis x|y|z          the sweep axis (default z)
  --bbox X0,Y0,Z0,X1,Y1,Z1
                        the bounding box of the points; without it a first pass over INPUT
                        computes it and checks the order (with it, INPUT must be sorted)
  --tmp-dir DIR         where to sort an unsorted INPUT (default: the system's temporary
                        folder); the files are removed on success and on error
  --memory-limit MB     memory for one sorted run (default 1024)
  --quiet               no progress on stderr
  --help                this text
  --version             the version

Progress goes to stderr for work longer than a second. Exit code 0 on success; 1 with
"error: ..." on stderr when the input cannot be reconstructed; 2 for a malformed command line.
)";
}

CliOptions parse_cli(int argc, char** argv) {
  CliOptions o;
  std::vector<std::string> positional;
  Arguments args(argc, argv);
  while (args.next()) {
    const std::string arg = args.current();
    auto value = [&] { return args.value(); };
    if (arg == "--help" || arg == "-h") {
      o.help = true;
    } else if (arg == "--version") {
      o.version = true;
    } else if (arg == "--raw") {
      o.mode = core::SurfaceMode::raw;
    } else if (arg == "--quiet" || arg == "-q") {
      o.quiet = true;
    } else if (arg == "--pocket-ratio") {
      o.pocket_ratio = parse_number(arg, value());
      if (o.pocket_ratio < 0) throw UsageError("--pocket-ratio must be >= 0");
    } else if (arg == "--pocket-k") {
      const double k = parse_number(arg, value());
      if (k < 1 || k > 64 || k != std::floor(k)) throw UsageError("--pocket-k must be an integer in [1, 64]");
      o.pocket_k = static_cast<int>(k);
    } else if (arg == "--format") {
      const std::string f = value();
      o.output_format = core::parse_mesh_format(f);
      if (!o.output_format) throw UsageError("unknown output format '" + f + "' (ply, ply-ascii, off, obj)");
    } else if (arg == "--input-format") {
      const std::string f = value();
      o.input_format = parse_point_format(f);
      if (!o.input_format) throw UsageError("unknown input format '" + f + "' (ply, xyz, off, obj)");
    } else if (arg == "--stats") {
      o.stats_path = value();
    } else if (arg == "--stream") {
      o.stream = true;
    } else if (arg == "--slice-points") {
      const double n = parse_number(arg, value());
      if (n < 1 || n != std::floor(n)) throw UsageError("--slice-points must be a positive integer");
      o.slice_points = static_cast<std::uint64_t>(n);
    } else if (arg == "--slice-thickness") {
      o.slice_thickness = parse_number(arg, value());
      if (o.slice_thickness <= 0) throw UsageError("--slice-thickness must be > 0");
    } else if (arg == "--axis") {
      const std::string a = value();
      if (a != "x" && a != "y" && a != "z") throw UsageError("--axis must be x, y or z");
      o.axis = a == "x" ? streaming::Axis::x : a == "y" ? streaming::Axis::y : streaming::Axis::z;
    } else if (arg == "--tmp-dir") {
      o.tmp_dir = value();
    } else if (arg == "--memory-limit") {
      const double mb = parse_number(arg, value());
      if (mb < 1 || mb != std::floor(mb)) throw UsageError("--memory-limit must be a whole number of MB >= 1");
      o.memory_limit_mb = static_cast<std::uint64_t>(mb);
    } else if (arg == "--bbox") {
      o.bounds = parse_box(value());
    } else if (arg.size() > 1 && arg[0] == '-') {
      throw UsageError("unknown flag " + arg + " (see --help)");
    } else {
      positional.push_back(arg);
    }
  }
  if (o.help || o.version) return o;
  if (positional.size() != 2) throw UsageError("expected INPUT and OUTPUT (see --help)");
  o.input = positional[0];
  o.output = positional[1];
  return o;
}

}  // namespace convect::tools
