#!/usr/bin/env bash
# Peer benchmark (issue 3): `convect` in its default mode against CGAL's advancing front surface
# reconstruction (`convect-afsr`, default parameters) on the same inputs. Inputs: simulated scans
# of the shared meshes (area-weighted samples, --rotate --seed 3, Gaussian noise 0, 0.05% and
# 0.2% of the diagonal), measured against the mesh turned by the same rotation; and the shared
# point sets as they are, measured against their own points. Prints one markdown row per input
# and method: convect-eval's figures, total time and peak RSS from the tool's --stats file, and
# for convect its Delaunay time and total / Delaunay. Every model runs with the defaults (until
# the nineteenth session the open one, mech-holes-shark, ran with `--open`).
#
#   tools/bench-quality.sh [--convect-only] [POINTS...]     (default 100000)
#
# --convect-only skips the advancing front (most of the time on noisy 1M scans: 58 minutes in all).
# Needs the build (scripts/build.sh). Works in a temporary folder, removed at the end.
set -euo pipefail
peer=1
if [ "${1:-}" = "--convect-only" ]; then
  peer=0
  shift
fi
points=("$@")
[ ${#points[@]} -eq 0 ] && points=(100000)
root="$(cd "$(dirname "$0")/.." && pwd)"
bin="$root/build/bin"
datasets="$root/../shared/datasets"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

row() {  # input points noise method stats.json eval.json: one table row
  python3 - "$@" <<'EOF'
import json, sys
name, points, noise, method, stats_path, eval_path = sys.argv[1:]
s, e = json.load(open(stats_path)), json.load(open(eval_path))
g = lambda v: f"{v:.3g}"
sec = s["seconds"]
delaunay = f"{g(sec['delaunay'])} ({sec['total'] / sec['delaunay']:.2f}x)" if "delaunay" in sec else "-"
cells = [name, points, noise, method, e["triangles"], e["boundary_edges"],
         f"{e['non_manifold_edges']} / {e['non_manifold_vertices']}", e["components"],
         e["euler_characteristic"],
         f"{g(e['output_to_reference']['mean'])} / {g(e['output_to_reference']['max'])}",
         f"{g(e['reference_to_output']['mean'])} / {g(e['reference_to_output']['max'])}",
         f"{sec['total']:.2f}", delaunay, s["peak_rss_bytes"] >> 20]
print("| " + " | ".join(str(c) for c in cells) + " |")
EOF
}

run() {  # input points noise scan reference [convect flags]: both methods on one point file
  local name=$1 n=$2 noise=$3 scan=$4 ref=$5 flags=${6:-}
  local -a methods=("convect${flags:+ $flags}:convect $flags")
  [ "$peer" = 1 ] && methods+=("advancing front:convect-afsr")
  for m in "${methods[@]}"; do
    local method=${m%%:*} command=${m#*:}
    # shellcheck disable=SC2086  # the command's flags are words
    if "$bin/"$command "$scan" "$work/out.ply" --quiet --stats "$work/s.json" &&
      "$bin/convect-eval" "$work/out.ply" "$ref" --json "$work/e.json" > /dev/null; then
      row "$name" "$n" "$noise" "$method" "$work/s.json" "$work/e.json"
    else
      echo "| $name | $n | $noise | $method | failed | | | | | | | | | |"
    fi
    rm -f "$work/out.ply" "$work/s.json" "$work/e.json"
  done
}

echo "Distances are fractions of the reference's bounding-box diagonal; time and memory are the whole"
echo "tool run (read, reconstruct, write). Delaunay: convect's triangulation time (total / Delaunay)."
echo
echo "| input | points | noise | method | triangles | boundary edges | non-manifold edges / vertices |" \
  "components | Euler | out->ref mean / max | ref->out mean / max | total s | Delaunay s | peak RSS MB |"
echo "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"
for model in triceratops knot2 mech-holes-shark; do
  flags=""  # the default tells the open model (mech-holes-shark, 304 boundary edges) by its sheet
  for n in "${points[@]}"; do
    for noise in 0 0.0005 0.002; do
      "$bin/convect-sample" "$datasets/$model.off" "$work/scan.ply" --points "$n" --noise "$noise" --rotate \
        --seed 3 --reference-out "$work/ref.ply"
      run "$model" "$n" "$(awk "BEGIN { print $noise * 100 }")%" "$work/scan.ply" "$work/ref.ply" "$flags"
    done
  done
done
for cloud in kitten sphere_20k blobby; do
  file="$datasets/$cloud.xyz"
  run "$cloud.xyz" "$(grep -c . "$file")" "as is" "$file" "$file"
done
