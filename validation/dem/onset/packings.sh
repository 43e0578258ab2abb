#!/usr/bin/env bash
# Issue 22 item 7: the 2,000-particle phase diagram of a variant on three packings (pack seeds
# 1, 2, 3), pooled by `attrition dem pool`. Pack seed 1 is the onset screen's own run
# (validation/dem/onset/VARIANT/phases/n2000, from run.sh); seeds 2 and 3 run here on the same
# grid (10 speeds 2-400 m/s x 8 orientations, bisection to 3 %).
#
#   validation/dem/onset/packings.sh VARIANT
#
# Outputs: validation/dem/onset/VARIANT/phases/n2000_pack{2,3}, .../n2000_pooled. Resumable.
# Environment: BIN (default target/release/attrition), THREADS (2).
set -euo pipefail
cd "$(dirname "$0")/../../.."
v=${1:?usage: packings.sh VARIANT}
bin=${BIN:-target/release/attrition}
threads=${THREADS:-2}
params=validation/dem/variants/$v.toml
out=validation/dem/onset/$v/phases
samples=validation/dem/onset/samples
[ -f "$out/n2000/phases_summary.json" ] || { echo "run validation/dem/onset/run.sh $v first" >&2; exit 2; }
for s in 2 3; do
  f=$samples/n2000_pack$s
  [ -f "$f/sample.json" ] || "$bin" dem pack --particles 2000 --seed $s --out "$f" > /dev/null
  "$bin" dem phases --sample "$f/sample.json" --params "$params" \
    --v0-min 2 --v0-max 400 --velocities 10 --samples 8 --va-tolerance 0.03 --seed 1 \
    --threads "$threads" --out "$out/n2000_pack$s" > "$out/n2000_pack$s.log" 2>&1
done
"$bin" dem pool --runs "$out/n2000,$out/n2000_pack2,$out/n2000_pack3" --out "$out/n2000_pooled"
