#!/usr/bin/env bash
# One command on a fresh Debian 12 machine: installs the packages, builds, and runs the
# default case. Extra arguments go to the orchestrator (e.g. --out DIR).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install_deps.sh
scripts/build.sh
CASE=${CFDDEM_CASE:-configs/study_quick.yaml}
OUT=${CFDDEM_OUT:-runs/default}
if [ -e "$OUT/checkpoints" ] || [ -e "$OUT/final" ]; then
  OUT="$OUT-$(date +%Y%m%d-%H%M%S)"   # never overwrite an earlier run
fi
build/bin/orchestrator run "$CASE" --out "$OUT" "$@"
# An --out among the extra arguments is the orchestrator's last word: name that one.
prev=""
for a in "$@"; do
  if [ "$prev" = "--out" ]; then OUT=$a; fi
  prev=$a
done
echo "setup: outputs in $OUT (summary.json, diagnostics.h5, snapshots/*.xdmf, plots/)"
