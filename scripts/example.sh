#!/usr/bin/env bash
# Sets up, builds, and reconstructs a generated example: a 100k-point scan of a torus.
# The mesh lands in build/example/torus.ply (figures in build/example/torus.json).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup-deps.sh
bash scripts/build.sh
mkdir -p build/example
build/bin/convect-sample torus build/example/torus.xyz --points 100000 --seed 7
build/bin/convect build/example/torus.xyz build/example/torus.ply --stats build/example/torus.json
echo "mesh: build/example/torus.ply"
cat build/example/torus.json
