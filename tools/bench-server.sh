#!/usr/bin/env bash
# Server benchmark (issue 5): a simulated scan replayed to convectd over loopback, against
# `convect --stream` on the same file; then CLIENTS concurrent replays. Prints the figures.
#
#   tools/bench-server.sh [POINTS] [CLIENTS] [SLICE_POINTS]     (defaults 1000000 4 50000)
#
# Needs the build (scripts/build.sh). Works in a temporary folder, removed at the end.
set -euo pipefail
points=${1:-1000000}
clients=${2:-4}
slice=${3:-50000}
bin="$(cd "$(dirname "$0")/.." && pwd)/build/bin"
work=$(mktemp -d)
trap 'kill "$server" 2>/dev/null || true; rm -rf "$work"' EXIT
calc() { awk "BEGIN { print $1 }"; }
field() { grep -o "\"$2\": [0-9.e+-]*" "$1" | head -1 | awk '{print $2}'; }

"$bin/convect-sample" torus "$work/scan.ply" --points "$points" --seed 3 --sort x
for i in $(seq 1 "$clients"); do
  "$bin/convect-sample" torus "$work/scan$i.ply" --points $((points / clients)) --seed $((10 + i)) --sort x
done

"$bin/convectd" --listen 127.0.0.1:0 --threads 2 --max-session-memory 20000 --quiet > "$work/listen.txt" &
server=$!
for _ in $(seq 50); do grep -q listening "$work/listen.txt" 2>/dev/null && break; sleep 0.1; done
address=$(awk '{print $NF}' "$work/listen.txt")

flags=(--axis x --slice-points "$slice" --quiet)
"$bin/convect" "$work/scan.ply" "$work/local.ply" --stream "${flags[@]}" --stats "$work/local.json"
"$bin/convect-replay" --connect "$address" "$work/scan.ply" "$work/remote.ply" "${flags[@]}" --stats "$work/remote.json"
cmp -s "$work/local.ply" "$work/remote.ply" && same="identical files" || same="FILES DIFFER"

local_s=$(field "$work/local.json" stream)
remote_s=$(field "$work/remote.json" stream)
echo "input: torus, $points points sorted along x, slices of $slice points, exact regime"
printf 'convect --stream:   %8.1f s  %8.0f points/s\n' "$local_s" "$(calc "$points / $local_s")"
printf 'convect-replay:     %8.1f s  %8.0f points/s  (%.0f%% of --stream; %s)\n' "$remote_s" \
  "$(field "$work/remote.json" points_per_second)" "$(calc "100 * $local_s / $remote_s")" "$same"
printf '  lag slice -> processed: median %.2f s, p99 %.2f s, max %.2f s\n' \
  "$(field "$work/remote.json" median)" "$(field "$work/remote.json" p99)" "$(field "$work/remote.json" max)"
printf '  server engine memory at the end: %.0f MB; bytes sent %s, received %s\n' \
  "$(calc "$(field "$work/remote.json" server_memory_bytes) / 1048576")" \
  "$(field "$work/remote.json" bytes_sent)" "$(field "$work/remote.json" bytes_received)"

start=$(date +%s.%N)
pids=()
for i in $(seq 1 "$clients"); do
  "$bin/convect-replay" --connect "$address" "$work/scan$i.ply" "$work/out$i.ply" "${flags[@]}" --stats "$work/c$i.json" &
  pids+=($!)
done
wait "${pids[@]}"
end=$(date +%s.%N)
total=$(calc "$end - $start")
echo "$clients concurrent clients, $((points / clients)) points each:"
printf '  wall %.1f s, total %.0f points/s\n' "$total" "$(calc "$points / $total")"
for i in $(seq 1 "$clients"); do
  printf '  client %d: %.1f s, lag median %.2f s p99 %.2f s, server engine memory %.0f MB\n' "$i" \
    "$(field "$work/c$i.json" stream)" "$(field "$work/c$i.json" median)" "$(field "$work/c$i.json" p99)" \
    "$(calc "$(field "$work/c$i.json" server_memory_bytes) / 1048576")"
done
printf 'convectd peak RSS: %s\n' "$(grep VmHWM /proc/$server/status | awk '{print $2, $3}')"
"$bin/convect-replay" --status "$address" | grep -E "^convectd_(sessions_total|sessions_finished_total|points_total|triangles_total) "
