#!/usr/bin/env bash
# Runs the regression cases with two builds and h5diffs their final states, for changes that
# must not change a result (refactors, build options).
#   usage: scripts/compare_final_states.sh OLD_BIN_DIR NEW_BIN_DIR [WORK_DIR]
# OLD_BIN_DIR / NEW_BIN_DIR hold orchestrator and the services (e.g. build/bin of two
# checkouts). The cases are read from this checkout. Excluded from the comparison: the
# stored Configure message (/setup) and the orchestrator's config_hash attribute, whose bytes
# change when setup fields are added, removed or made optional; everything else must match.
set -u
cd "$(dirname "$0")/.."
OLD=$(realpath "$1"); NEW=$(realpath "$2"); WORK=${3:-$(mktemp -d)}
CASES="configs/mock_quick.yaml tests/integration/cases/dem_with_mock_fluid.yaml
       tests/integration/cases/fluid_with_mock_dem.yaml tests/integration/cases/study_tiny.yaml"
mkdir -p "$WORK"
status=0
for c in $CASES; do
  n=$(basename "$c" .yaml)
  for side in old new; do
    bin=$OLD; [ $side = new ] && bin=$NEW
    rm -rf "$WORK/$side/$n"
    if ! "$bin/orchestrator" run "$c" --out "$WORK/$side/$n" > "$WORK/$side-$n.log" 2>&1; then
      echo "RUN FAILED: $side $n (see $WORK/$side-$n.log)"; status=1; continue 2
    fi
  done
  for f in "$WORK/old/$n"/final/*.h5; do
    b=$(basename "$f")
    h5diff --exclude-path /setup "$f" "$WORK/new/$n/final/$b" > "$WORK/$n.$b.diff" 2>&1
    if grep -E '^(attribute|dataset|group|Not comparable)' "$WORK/$n.$b.diff" |
       grep -vE 'config_hash|is an empty dataset' | grep -q .; then
      echo "DIFFERENT: $n/final/$b (see $WORK/$n.$b.diff)"; status=1
    else
      echo "IDENTICAL: $n/final/$b"
    fi
  done
done
exit $status
