#!/usr/bin/env bash
# Phase diagrams on the default DEM parameters (the `paper` solid, stretching-only breaking
# rule), validation/dem/phases/RESULTS.md §0:
#   n2000    three independent 2,000-particle packings (pack seeds 1, 2, 3; seed 1 is the
#            committed validation/dem/phases/n2000/sample) x 8 orientations, pooled;
#   fourway  the 2,000-particle packing 1 with raw/calibrated beams x literal/stretching rule;
#   n12000   the 12,000-particle sample (pack seed 1, packed into out/, not committed) x 8
#            orientations.
# Every sweep is resumable: rerun the same stage after a kill.
# Usage: validation/dem/phases/run_defaults.sh [n2000|fourway|n12000|all] [BIN]
set -euo pipefail
STAGE=${1:-all}
BIN=${2:-target/release/attrition}
P=validation/dem/phases
D=$P/defaults
GRID=(--v0-min 1 --v0-max 1000 --velocities 16 --samples 8 --va-tolerance 0.02 --seed 1 --threads 2)
mkdir -p "$D"
sample_of() { # packing seed -> sample file
  if [ "$1" = 1 ]; then echo "$P/n2000/sample/sample.json"; else echo "$D/n2000_pack$1/sample/sample.json"; fi
}
if [ "$STAGE" = n2000 ] || [ "$STAGE" = all ]; then
  for s in 1 2 3; do
    f=$(sample_of $s)
    [ -f "$f" ] || "$BIN" dem pack --particles 2000 --seed $s --out "$(dirname "$f")" --threads 2
    mkdir -p "$D/n2000_pack$s"
    /usr/bin/time -v "$BIN" dem phases --sample "$f" "${GRID[@]}" --out "$D/n2000_pack$s/run" \
      2> "$D/n2000_pack$s/time.txt"
  done
  "$BIN" dem pool --runs "$D/n2000_pack1/run,$D/n2000_pack2/run,$D/n2000_pack3/run" --out "$D/n2000_pooled"
  cp "$D/n2000_pack1/run/phases.png" figures/dem_phases_n2000.png
fi
if [ "$STAGE" = fourway ] || [ "$STAGE" = all ]; then
  f=$(sample_of 1)
  for v in "paper literal" "table1-beams stretching" "table1-beams literal"; do
    set -- $v
    extra=()
    [ "$2" = literal ] && extra=(--params "$P/literal.toml")
    mkdir -p "$D/n2000_pack1_$1_$2"
    /usr/bin/time -v "$BIN" dem phases --sample "$f" --preset "$1" "${extra[@]}" "${GRID[@]}" \
      --out "$D/n2000_pack1_$1_$2/run" 2> "$D/n2000_pack1_$1_$2/time.txt"
  done
fi
if [ "$STAGE" = n12000 ] || [ "$STAGE" = all ]; then
  SAMPLE=out/n12000/sample
  [ -f "$SAMPLE/sample.json" ] || "$BIN" dem pack --particles 12000 --seed 1 --out "$SAMPLE" --threads 2
  mkdir -p "$D/n12000"
  /usr/bin/time -v "$BIN" dem phases --sample "$SAMPLE/sample.json" "${GRID[@]}" --out "$D/n12000/run" \
    2> "$D/n12000/time.txt"
  cp "$D/n12000/run/phases_summary.json" validation/dem/phases_summary.json
  cp "$D/n12000/run/phases.png" figures/dem_phases_n12000.png
  cp "$D/n12000/run/fragments.png" figures/dem_fragments_n12000.png
fi
