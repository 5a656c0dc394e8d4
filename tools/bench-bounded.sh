#!/usr/bin/env bash
# Bounded streaming regime benchmark (issue 4): scans of the shared models and a torus, sorted
# along x, streamed with --max-lag N (and --evict) against the exact regime and the in-core
# result on the same file, at the default density rule (the open model at --pocket-ratio 0).
# Prints one table row per run: time, peak RSS, peak vertices held and what held the samples
# still to retire then (a cell not final / a final cell unswept / an undecided facet: `held_by`
# in --stats), forced seals, scaffolding points, triangles differing from in-core, components.
#
#   tools/bench-bounded.sh [POINTS] [SLICE_POINTS] [LAGS...]     (defaults 200000 10000 1 2 4)
#
# BOUNDED_FLAGS adds flags to the bounded runs, e.g. BOUNDED_FLAGS="--horizon-depth 0.005".
#
# Needs the build (scripts/build.sh). Works in a temporary folder, removed at the end.
set -euo pipefail
points=${1:-200000}
slice=${2:-10000}
shift $(( $# < 2 ? $# : 2 ))
lags=("$@")
[ ${#lags[@]} -eq 0 ] && lags=(1 2 4)
root="$(cd "$(dirname "$0")/.." && pwd)"
bin="$root/build/bin"
datasets="$root/../shared/datasets"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
field() { grep -o "\"$2\": [0-9.e+-]*" "$1" | head -1 | awk '{print $2}'; }
quality() { "$bin/convect-eval" "$1" "$2" --samples 1000 --json "$work/q.json" > /dev/null; }

echo "| input | regime | time s | peak RSS MB | peak vertices | held by not final / unswept / facet | forced seals | scaffolding | triangles missing / extra | components |"
echo "|---|---|---|---|---|---|---|---|---|---|"
run() {  # name, file, regime flags...
  local name=$1 file=$2
  shift 2
  local start end
  start=$(date +%s.%N)
  # shellcheck disable=SC2086  # $ratio is zero or two words
  "$bin/convect" "$file" "$work/out.ply" --stream --axis x --slice-points "$slice" --evict --quiet \
    --stats "$work/s.json" $ratio "$@"
  end=$(date +%s.%N)
  quality "$work/out.ply" "$work/in.ply"
  echo "| $name | ${*} | $(awk "BEGIN { printf \"%.1f\", $end - $start }") |" \
    "$(( $(field "$work/s.json" peak_rss_bytes) >> 20 )) | $(field "$work/s.json" peak_vertices) |" \
    "$(field "$work/s.json" cell_not_final) / $(field "$work/s.json" cell_unswept) / $(field "$work/s.json" facet_undecided) |" \
    "$(field "$work/s.json" forced_seals) | $(field "$work/s.json" scaffold_inserted) |" \
    "$(field "$work/q.json" reference_triangles_missing) / $(field "$work/q.json" triangles_not_in_reference) |" \
    "$(field "$work/q.json" components) |"
}
for model in torus triceratops knot2 mech-holes-shark; do
  # The open model is swept through at the default density rule (README "Pockets"): without it
  # it streams as a closed blob, a surface to compare.
  ratio=""
  [ "$model" = mech-holes-shark ] && ratio="--pocket-ratio 0"
  source=$model
  [ "$model" != torus ] && source="$datasets/$model.off"
  "$bin/convect-sample" "$source" "$work/scan.ply" --points "$points" --seed 3 --sort x
  # shellcheck disable=SC2086  # $ratio is zero or two words
  "$bin/convect" "$work/scan.ply" "$work/in.ply" --quiet $ratio
  run "$model $points" "$work/scan.ply" --exact
  # shellcheck disable=SC2086  # BOUNDED_FLAGS is a list of words
  for lag in "${lags[@]}"; do run "$model $points" "$work/scan.ply" --max-lag "$lag" ${BOUNDED_FLAGS:-}; done
done
