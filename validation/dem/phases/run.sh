#!/usr/bin/env bash
# Phase diagram of single impacts at 2,000 particles (validation/dem/phases/RESULTS.md).
# Usage: validation/dem/phases/run.sh [BIN]   (BIN defaults to target/release/attrition)
set -euo pipefail
BIN=${1:-target/release/attrition}
OUT=validation/dem/phases/n2000
# The committed sample is used as it is: a re-pack with a later version of the packer can differ
# in the last bits, which gives another sample of the same statistics (RESULTS.md §1c).
[ -f "$OUT/sample/sample.json" ] || nice "$BIN" dem pack --particles 2000 --seed 1 --out "$OUT/sample" --threads 2
/usr/bin/time -v nice "$BIN" dem phases --sample "$OUT/sample/sample.json" --v0-min 4 --v0-max 1000 \
  --velocities 14 --samples 4 --va-tolerance 0.02 --seed 1 --threads 2 --out "$OUT/run" 2> "$OUT/time.txt"
cp "$OUT/run/phases.png" figures/dem_phases_n2000.png
# The same with compression not counting in the breaking rule (beam.compression_breaks = false).
/usr/bin/time -v nice "$BIN" dem phases --sample "$OUT/sample/sample.json" --params validation/dem/phases/tension_only.toml \
  --v0-min 4 --v0-max 1000 --velocities 14 --samples 4 --va-tolerance 0.02 --seed 1 --threads 2 \
  --out validation/dem/phases/n2000_tension/run 2> validation/dem/phases/n2000_tension_time.txt
cp validation/dem/phases/n2000_tension/run/phases.png figures/dem_phases_n2000_tension.png
