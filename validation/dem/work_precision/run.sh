#!/usr/bin/env bash
# The DEM's speed against accuracy over the body size (issue 13 item 6): the same sequence
# study at N = 300 and 1,000 as validation/dem/sequences at 2,000 and 12,000 (pack seed 1,
# default parameters), at the three abrasion-phase speeds of the n2000 grid that reach the
# bilinear window (22.4, 29.0, 37.4 m/s) x 8 sequences x 400 impacts, then the comparator's
# mu* of each. Resumable: rerun after a kill.
# Usage: validation/dem/work_precision/run.sh [BIN]
set -euo pipefail
BIN=${1:-target/release/attrition}
P=validation/dem/work_precision
for n in 300 1000; do
  mkdir -p "$P/n$n"
  /usr/bin/time -v "$BIN" dem sweep --particles $n --pack-seed 1 \
    --v0 22.43635875231176,28.98043719415294,37.433246153532224 --samples 8 --impacts 400 \
    --seed 1 --threads 2 --out "$P/n$n/run" 2> "$P/n$n/time.txt"
  "$BIN" compare --dem "$P/n$n/run" --out "$P/n$n/compare" > "$P/n$n/compare.txt"
done
# v_f of the small bodies (the phase diagram's grid of validation/dem/phases §0).
for n in 300 1000; do
  "$BIN" dem phases --particles $n --pack-seed 1 --v0-min 1 --v0-max 1000 --velocities 16 \
    --samples 8 --va-tolerance 0.02 --seed 1 --threads 2 --out "$P/n$n/phases" > "$P/n$n/phases.txt"
done
