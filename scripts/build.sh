#!/usr/bin/env bash
# Configures and builds into build/ (Release, -O3, Ninja). Usage: scripts/build.sh [targets...]
set -euo pipefail
cd "$(dirname "$0")/.."
if [ ! -f build/build.ninja ]; then
  cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release
fi
cmake --build build -j "${CFDDEM_JOBS:-2}" ${1:+--target "$@"}
