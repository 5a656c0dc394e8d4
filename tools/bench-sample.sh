#!/usr/bin/env bash
# Scan simulator benchmark (issue 4: files of any size, written without holding the points):
# convect-sample on the shared triceratops at each size, unsorted and sorted along x through
# the out-of-core sort (--memory-limit MB per run). Prints one table row per run: time, peak
# RSS (from /usr/bin/time), file size. Memory should not follow the number of points.
#
#   tools/bench-sample.sh [MEMORY_LIMIT_MB] [POINTS...]     (defaults 256 1000000 16000000)
#
# Needs the build (scripts/build.sh) and /usr/bin/time (Debian package `time`). Writes in a
# temporary folder (TMPDIR), removed at the end: 100M points need about 5 GB there at once.
set -euo pipefail
limit=${1:-256}
shift $(( $# < 1 ? $# : 1 ))
sizes=("$@")
[ ${#sizes[@]} -eq 0 ] && sizes=(1000000 16000000)
root="$(cd "$(dirname "$0")/.." && pwd)"
bin="$root/build/bin"
model="$root/../shared/datasets/triceratops.off"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

echo "| points | order | time s | peak RSS MB | file MB |"
echo "|---|---|---|---|---|"
for n in "${sizes[@]}"; do
  for order in drawn x; do
    flags=()
    [ "$order" = x ] && flags=(--sort x --memory-limit "$limit" --tmp-dir "$work")
    /usr/bin/time -f "%e %M" -o "$work/time" "$bin/convect-sample" "$model" "$work/scan.ply" --points "$n" \
      --seed 3 --quiet "${flags[@]}"
    read -r seconds kb < "$work/time"
    label=$order
    [ "$order" = x ] && label="sorted x, $limit MB runs"
    echo "| $n | $label | $seconds | $(( kb >> 10 )) | $(( $(stat -c %s "$work/scan.ply") >> 20 )) |"
    rm -f "$work/scan.ply"
  done
done
