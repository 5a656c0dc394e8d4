#include "cli_options.hpp"

#include <vector>

namespace convect::tools {

std::string help_text() {
  return R"(usage: convect INPUT OUTPUT [flags]

Reconstructs a triangle mesh from the points of INPUT by geometric convection (Chaine 2003):
an oriented surface starting on the convex hull shrinks inside the 3D Delaunay triangulation of
the points until its facets satisfy the oriented Gabriel property.

INPUT   points: .ply (ascii or binary), .xyz/.pts/.txt (3 or 6 columns), .off, .obj (v lines)
OUTPUT  mesh: .ply (binary, default), .off, .obj; the file appears only when complete

flags:
)" + reconstruction_flags_help() + R"(  --plug-tunnels        default surface, in-core: close the tunnels thinner than the sampling
                        that noise digs through a closed surface (a thin facet spanning a
                        tunnel's mouth is written on both sides; README "Tunnel plugs"); off by
                        default until the streaming engine does it too
  --stats FILE.json     write machine-readable figures (counts, time per stage, peak memory)
  --no-huge-pages       in-core: do not ask the kernel for transparent huge pages for the
                        heap (asked by default: fewer page faults, about a tenth faster where
                        faults are slow; the same output; README "Huge pages")

streaming (paper 001):
  --stream              reconstruct slice by slice along the sweep axis, writing patches as
                        they become certain; an INPUT not sorted along the axis is first
                        sorted out of core (zstd-compressed runs in --tmp-dir)
)" + regime_flags_help() + slicing_flags_help() + R"(  --evict               with --exact: free the vertices no pending decision can reach (less
                        memory, more time; the bounded regime always does; README "Eviction")
  --no-refinement       bounded regime without refinement by scaffolding points (forced
                        sealing alone), to measure what refinement buys
  --no-face-scaffolding bounded regime without the scaffolding grid on the box's faces,
                        inserted in each slice's slab (README "Face scaffolding"), to measure
                        what it buys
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
    if (parse_shared_flag(args, o)) continue;
    if (arg == "--help" || arg == "-h") {
      o.help = true;
    } else if (arg == "--version") {
      o.version = true;
    } else if (arg == "--quiet" || arg == "-q") {
      o.quiet = true;
    } else if (arg == "--stats") {
      o.stats_path = value();
    } else if (arg == "--stream") {
      o.stream = true;
    } else if (arg == "--evict") {
      o.evict = true;
    } else if (arg == "--no-refinement") {
      o.refine = false;
    } else if (arg == "--no-face-scaffolding") {
      o.face_scaffolding = false;
    } else if (arg == "--plug-tunnels") {
      o.plug_tunnels = true;
    } else if (arg == "--no-huge-pages") {
      o.huge_pages = false;
    } else if (arg.size() > 1 && arg[0] == '-') {
      throw UsageError("unknown flag " + arg + " (see --help)");
    } else {
      positional.push_back(arg);
    }
  }
  if (o.help || o.version) return o;
  if (positional.size() != 2) throw UsageError("expected INPUT and OUTPUT (see --help)");
  if (o.horizon_depth && !o.stream) throw UsageError("--horizon-depth needs --stream");
  if (o.bounds && !o.stream) throw UsageError("--bbox needs --stream (in-core, the points' own box is used)");
  if (!o.refine && (!o.stream || o.max_lag == 0))
    throw UsageError("--no-refinement applies to the bounded streaming regime (--stream without --exact)");
  if (!o.face_scaffolding && (!o.stream || o.max_lag == 0))
    throw UsageError("--no-face-scaffolding applies to the bounded streaming regime (--stream without --exact)");
  if (o.plug_tunnels && o.stream) throw UsageError("--plug-tunnels is in-core only for now (it cannot be used with --stream)");
  if (o.plug_tunnels && (o.mode == core::SurfaceMode::raw || o.open))
    throw UsageError(std::string("--plug-tunnels applies to the default surface with its thin facets dropped, not to ") +
                     (o.open ? "--open" : "--raw"));
  check_shared_flags(o);
  o.input = positional[0];
  o.output = positional[1];
  check_paths(o.input, o.output, o.stats_path);
  return o;
}

}  // namespace convect::tools
