#!/usr/bin/env bash
# Phase diagram of single impacts at 12,000 particles, rule as written and tension-only
# (validation/dem/phases/RESULTS.md). The 12,000-particle sample is packed from seed 1 into
# out/ (2 MB, not committed; `dem pack` is deterministic).
# Usage: validation/dem/phases/run_n12000.sh [BIN]   (BIN defaults to target/release/attrition)
set -euo pipefail
BIN=${1:-target/release/attrition}
SAMPLE=out/n12000/sample
[ -f "$SAMPLE/sample.json" ] || "$BIN" dem pack --particles 12000 --seed 1 --out "$SAMPLE" --threads 2
D=validation/dem/phases
/usr/bin/time -v "$BIN" dem phases --sample "$SAMPLE/sample.json" --v0-min 1 --v0-max 1000 \
  --velocities 16 --samples 4 --va-tolerance 0.02 --seed 1 --threads 2 --out "$D/n12000/run" \
  2> "$D/n12000/time.txt"
cp "$D/n12000/run/phases.png" figures/dem_phases_n12000.png
/usr/bin/time -v "$BIN" dem phases --sample "$SAMPLE/sample.json" --params "$D/tension_only.toml" \
  --v0-min 1 --v0-max 1000 --velocities 16 --samples 4 --va-tolerance 0.02 --seed 1 --threads 2 \
  --out "$D/n12000_tension/run" 2> "$D/n12000_tension/time.txt"
cp "$D/n12000_tension/run/phases.png" figures/dem_phases_n12000_tension.png
