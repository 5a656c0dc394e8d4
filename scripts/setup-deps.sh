#!/usr/bin/env bash
# Installs the Debian packages Convect builds against. Idempotent: safe to rerun.
set -euo pipefail
packages=(
  build-essential cmake
  libcgal-dev libgmp-dev libmpfr-dev libboost-dev
  libtbb-dev
  libprotobuf-dev protobuf-compiler
  libzstd-dev
  libgtest-dev googletest
  time  # /usr/bin/time, peak RSS in tools/bench-sample.sh
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "setup-deps: all packages present"
  exit 0
fi
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
echo "setup-deps: installing ${missing[*]}"
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq "${missing[@]}"
