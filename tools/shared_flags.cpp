#include "shared_flags.hpp"

#include <unistd.h>

#include <cmath>
#include <filesystem>

#include "convect/core/error.hpp"
#include "convect/core/nested_passes.hpp"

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

bool parse_shared_flag(Arguments& args, SharedFlags& f) {
  const std::string arg = args.current();
  if (arg == "--raw") {
    f.mode = core::SurfaceMode::raw;
  } else if (arg == "--smooth") {
    const std::string value = args.value();
    if (value != "auto") {
      const double k = parse_number(arg, value);
      if ((k != 0 && (k < 3 || k > 64)) || k != std::floor(k))
        throw UsageError("--smooth must be auto, 0 or an integer in [3, 64] (24: the measured best)");
      f.smooth = static_cast<int>(k);
    }
  } else if (arg == "--pocket-ratio") {
    f.pocket_ratio = parse_number(arg, args.value());
    if (f.pocket_ratio < 0) throw UsageError("--pocket-ratio must be >= 0");
  } else if (arg == "--pocket-k") {
    const double k = parse_number(arg, args.value());
    if (k < 1 || k > 64 || k != std::floor(k)) throw UsageError("--pocket-k must be an integer in [1, 64]");
    f.pocket_k = static_cast<int>(k);
  } else if (arg == "--bubble-cells") {
    const double n = parse_number(arg, args.value());
    if (n < 0 || n > 100 || n != std::floor(n)) throw UsageError("--bubble-cells must be an integer in [0, 100]");
    f.bubble_cells = static_cast<std::size_t>(n);
  } else if (arg == "--fill-holes") {
    const double n = parse_number(arg, args.value());
    if (n < 0 || n > 1000 || n != std::floor(n)) throw UsageError("--fill-holes must be an integer in [0, 1000]");
    f.fill_holes = static_cast<std::size_t>(n);
  } else if (arg == "--open" || arg == "--closed") {
    (arg == "--open" ? f.open : f.closed) = true;
    if (f.open && f.closed) throw UsageError("--open and --closed exclude each other");
  } else if (arg == "--nested") {
    f.nested = true;
  } else if (arg == "--format") {
    const std::string name = args.value();
    f.output_format = core::parse_mesh_format(name);
    if (!f.output_format) throw UsageError("unknown output format '" + name + "' (ply, ply-ascii, off, obj)");
  } else if (arg == "--input-format") {
    const std::string name = args.value();
    f.input_format = parse_point_format(name);
    if (!f.input_format) throw UsageError("unknown input format '" + name + "' (ply, xyz, off, obj)");
  } else if (arg == "--slice-points") {
    f.slice_points = args.whole_number(1, 4294967294u, " (a stream's most points)");
  } else if (arg == "--slice-thickness") {
    f.slice_thickness = parse_number(arg, args.value());
    if (f.slice_thickness <= 0) throw UsageError("--slice-thickness must be > 0");
  } else if (arg == "--axis") {
    const std::string a = args.value();
    if (a != "x" && a != "y" && a != "z") throw UsageError("--axis must be x, y or z");
    f.axis = a == "x" ? streaming::Axis::x : a == "y" ? streaming::Axis::y : streaming::Axis::z;
  } else if (arg == "--tmp-dir") {
    f.tmp_dir = args.value();
  } else if (arg == "--memory-limit") {
    f.memory_limit_mb = args.whole_number(1, 1073741824, " MB");
  } else if (arg == "--bbox") {
    f.bounds = parse_box(args.value());
  } else if (arg == "--min-spacing") {
    const std::string value = args.value();
    if (value == "auto") {
      f.min_spacing_auto = true;
      f.min_spacing.reset();
    } else {
      f.min_spacing_auto = false;
      f.min_spacing = parse_number(arg, value);
      if (!(*f.min_spacing >= 0)) throw UsageError("--min-spacing must be >= 0 (0 keeps every point) or auto");
    }
  } else if (arg == "--denoise") {
    const std::string value = args.value();
    if (value == "auto") {
      f.denoise.reset();
    } else {
      const double k = parse_number(arg, value);
      if (k != std::floor(k) || (k != 0 && (k < 3 || k > 64)))
        throw UsageError("--denoise must be a number of neighbours in [3, 64], 0 for none, or auto");
      f.denoise = static_cast<int>(k);
    }
  } else if (arg == "--exact") {
    f.max_lag = 0;
  } else if (arg == "--max-lag") {
    const double n = parse_number(arg, args.value());
    if (n < 1 || n > 1e6 || n != std::floor(n)) throw UsageError("--max-lag must be an integer in [1, 1000000] (--exact: no horizon)");
    f.max_lag = static_cast<unsigned>(n);
  } else if (arg == "--horizon-depth") {
    const double d = parse_number(arg, args.value());
    if (!(d >= 0 && d <= 1)) throw UsageError("--horizon-depth must be a fraction of the box's diagonal in [0, 1]");
    f.horizon_depth = d;
  } else {
    return false;
  }
  return true;
}

std::string reconstruction_flags_help() {
  return R"(  --raw                 write the raw convection result exactly as defined (surface facets and
                        thin facets; see README "Raw mode"); default: the surface without its
                        thin facets, split where it touches itself (one vertex per fan)
  --pocket-ratio A      density rule of paper section 3.5: a facet whose diametral radius exceeds
                        A times the largest rho of its vertices is opened too, which digs out
                        pockets (default 5, chosen by measurement: README "Pockets"); 0 disables
                        it (the plain SHRINK)
  --pocket-k K          rho(v) is the distance from v to its K-th nearest other point (default 4)
  --bubble-cells K      default surface: drop the small closed components the convection leaves
                        beside the surface, unswept regions of at most K Delaunay cells
                        (default 8, at most 100; 0 keeps them; see README "Default mode")
  --fill-holes K        default surface: close the holes of at most K edges in the thin sheets
                        (open surfaces) with triangles of the hole's samples (default 24, at most
                        1000; 0 leaves them; see README "Open surfaces")
  --open                default surface: the input samples surfaces with boundaries; keep every
                        thin sheet the convection on thin parts leaves (paper section 3.2),
                        oriented sheet by sheet (see README "Open surfaces"; with --stream each
                        sheet is written once all its vertices have arrived)
  --closed              default surface: the input samples closed surfaces; drop every thin
                        facet, as for volumes. Without --open or --closed the sheets of at
                        least 100 facets are kept, the smaller ones (a volume's slivers) dropped
  --nested              default surface: run SHRINK again on the points it left
                        unreached, so that surfaces nested inside the first one are found too
                        (two concentric spheres give two surfaces, the inner one facing the
                        cavity; streamed, each pass is a stream fed the points as they are
                        decided); off by default: it also closes the pockets the first pass
                        leaves as cavities (see README "Nested components")
  --smooth K            default surface: move each vertex onto the plane of its K nearest
                        samples within 5 thinning spacings unless a triangle could turn over
                        (3 to 64, 0: none; needs thinned points); by default (auto) K = 24 where
                        the points were thinned for noise thicker than the sampling, none
                        elsewhere (README "Noise thicker than the sampling")
  --format F            output format: ply (binary), ply-ascii, off, obj (default: from OUTPUT's
                        extension)
  --input-format F      input format: ply, xyz, off, obj (default: from INPUT's extension/content)
)";
}

std::string slicing_flags_help() {
  return R"(  --slice-points N      points per slice (default 50000)
  --slice-thickness T   slices are bands of thickness T along the axis instead
  --axis x|y|z          the sweep axis (default z)
  --bbox X0,Y0,Z0,X1,Y1,Z1
                        the bounding box of the points; without it a first pass over INPUT
                        computes it and checks the order (with it, INPUT must be sorted)
  --tmp-dir DIR         where to sort an unsorted INPUT (default: the system's temporary
                        folder); the files have no name once open: none is left, however the
                        run ends
  --memory-limit MB     memory for sorting: half for a sorted run, half to merge runs
                        (default 1024)
  --min-spacing S|auto  drop a point closer than S to a point already kept, the points taken
                        along the axis: simplification, for noise thicker than the sampling;
                        0 keeps every point; auto (the default, but for --raw): where the
                        noise measured on the first 20000 points along the axis is thicker than
                        three quarters of their spacing (half with --denoise 0; from a tenth
                        they are denoised instead), S is twice its deviation, else 0;
                        streamed, memory follows a band of width S and the output's vertex
                        ids stay the points' positions
  --denoise K|auto|0    move each point to the least-squares plane of its K nearest points
                        (within 5 sample spacings, measured on the first 20000 points along
                        the axis), unless they spread more than 1.5 noise deviations from it,
                        before the triangulation; the points are then not thinned by
                        --min-spacing auto; auto (the default, with --min-spacing auto): K = 24
                        where the noise measured there is a tenth to three quarters of the
                        spacing, else none; 0: never; streamed, memory follows a band of 10
                        spacings
)";
}

std::string regime_flags_help() {
  return R"(  --max-lag N           bounded regime (default 2): a decision still waiting N slices (and
                        at least 0.5% of the box's diagonal, within 10 to 27 sample
                        spacings) after its region was loaded is
                        forced, by refinement with scaffolding points or by sealing; memory
                        follows the active band; counted in --stats (see README "Bounded
                        regime")
  --horizon-depth F     bounded regime: the horizon lies at least F times the box's diagonal
                        behind the newest slice, besides its own depth (default 0.002:
                        deeper than 27 spacings only on scans denser than 13,500 spacings
                        a diagonal).
                        Deeper holds more and lags more but forces fewer decisions (measured
                        in README "Bounded regime")
  --exact               exact regime: decisions wait as long as they must, and the output
                        equals the in-core one triangle for triangle (memory as the geometry
                        demands: a closed object stays until its end)
)";
}

namespace {

/// The surface flags, which in-core and streamed options share by name.
template <class Options>
Options surface_options(const SharedFlags& f) {
  Options o;
  o.mode = f.mode;
  o.pocket_ratio = f.pocket_ratio;
  o.pocket_k = f.pocket_k;
  o.bubble_cells = f.bubble_cells;
  o.fill_holes = f.fill_holes;
  if (f.open) o.thin_parts = core::ThinParts::convect;
  if (f.closed) o.thin_parts = core::ThinParts::drop;
  return o;
}

}  // namespace

void check_shared_flags(const SharedFlags& f) {
  if (f.horizon_depth && f.max_lag == 0) throw UsageError("--horizon-depth applies to the bounded regime, not to --exact");
  std::error_code ec;
  if (!f.tmp_dir.empty() && !std::filesystem::is_directory(f.tmp_dir, ec))
    throw UsageError("--tmp-dir " + f.tmp_dir + ": no such directory");
  if (f.mode != core::SurfaceMode::raw) return;
  if (f.nested) throw UsageError("--nested applies to the default surface, not to --raw");
  if (f.smooth.value_or(0) > 0) throw UsageError("--smooth applies to the default surface, not to --raw");
  if (f.open || f.closed)
    throw UsageError(std::string(f.open ? "--open" : "--closed") +
                     " applies to the default surface, not to --raw (which keeps every thin facet)");
}

void check_output_folder(const std::string& output) {
  const auto folder = std::filesystem::absolute(output).parent_path();
  if (!std::filesystem::is_directory(folder))
    throw core::OutputError(output, "the output folder " + folder.string() + " does not exist");
}

void check_paths(const std::string& input, const std::string& output, const std::string& side,
                 const std::string& side_flag) {
  namespace fs = std::filesystem;
  auto same = [](const std::string& a, const std::string& b) {
    std::error_code ec, ea, eb;
    if (fs::equivalent(a, b, ec)) return true;
    // Paths to a file still to be made: compared once absolute (weakly_canonical leaves a
    // relative path that names nothing relative).
    const fs::path ca = fs::weakly_canonical(fs::absolute(a, ea), ea), cb = fs::weakly_canonical(fs::absolute(b, eb), eb);
    return !ea && !eb && ca == cb;
  };
  auto replaceable = [](const std::string& path, const std::string& what) {
    std::error_code ec;
    const fs::file_status status = fs::status(path, ec);
    if (fs::exists(status) && !fs::is_regular_file(status))
      throw UsageError(what + " " + path + " exists and is not a regular file");
  };
  replaceable(output, "OUTPUT");
  if (same(input, output)) throw UsageError("OUTPUT " + output + " is the input file");
  if (side.empty()) return;
  const std::string named = side_flag + " " + side;
  replaceable(side, side_flag);
  if (same(side, input)) throw UsageError(named + " is the input file");
  if (same(side, output)) throw UsageError(named + " is the output file");
  const fs::path folder = fs::path(side).parent_path().empty() ? fs::path(".") : fs::path(side).parent_path();
  std::error_code ec;
  if (!fs::is_directory(folder, ec)) throw UsageError(named + ": no such directory " + folder.string());
  if (::access(folder.c_str(), W_OK) != 0) throw UsageError(named + ": cannot write in " + folder.string());
}

core::ReconstructionOptions reconstruction_options(const SharedFlags& f) {
  core::ReconstructionOptions o = surface_options<core::ReconstructionOptions>(f);
  o.nested = f.nested;
  return o;
}

streaming::StreamOptions stream_options(const SharedFlags& f) {
  streaming::StreamOptions o = surface_options<streaming::StreamOptions>(f);
  o.axis = f.axis;
  o.max_lag = f.max_lag;
  if (f.horizon_depth) o.horizon_depth = *f.horizon_depth;
  if (f.nested) o.nested_passes = core::kMaxNestedPasses;
  return o;
}

bool automatic_spacing(const SharedFlags& f) {
  return f.min_spacing_auto || (!f.min_spacing && f.mode != core::SurfaceMode::raw);
}

streaming::SliceSourceOptions slice_source_options(const SharedFlags& f, const std::string& input) {
  streaming::SliceSourceOptions o;
  o.input = input;
  o.input_format = f.input_format;
  o.axis = f.axis;
  o.slice_points = f.slice_points;
  o.slice_thickness = f.slice_thickness;
  o.bounds = f.bounds;
  o.tmp_dir = f.tmp_dir;
  o.memory_limit_bytes = f.memory_limit_mb << 20;
  o.automatic_spacing = automatic_spacing(f);
  o.min_spacing = o.automatic_spacing ? 0 : f.min_spacing.value_or(0);
  o.denoise_neighbours = f.denoise;
  return o;
}

}  // namespace convect::tools
