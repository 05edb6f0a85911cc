#!/usr/bin/env bash
# Builds and runs the whole test suite (unit, physics, integration, fuzz). Installs the
# Debian packages first if any is missing, so it works on a clean clone.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install_deps.sh
scripts/build.sh
cd build
ctest --output-on-failure -j "${CFDDEM_JOBS:-2}" "$@"
