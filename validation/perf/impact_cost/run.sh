#!/usr/bin/env bash
# What an abrasion-phase impact at 12,000 particles costs, and what each knob changes
# (issue 32 item 1; RESULTS: validation/perf/RESULTS.md §10).
#
# Every variant hits the same residue in the same orientation, one after the other in one
# process, and the sequence goes on with the baseline's residue: the ratios are measured on the
# same impacts in the same minutes. Run on a quiet machine (nothing else running): two
# processes, one per core, one thread each, as the study runs its sequences.
#
#   validation/perf/impact_cost/run.sh [IMPACTS]     (default 20; ~1 min per impact per core)
set -euo pipefail
cd "$(dirname "$0")/../../.."
IMPACTS=${1:-20}
OUT=validation/perf/impact_cost
SAMPLE=validation/dem/onset/samples/n12000/sample.json
cargo build --release --example impact_cost --bin attrition
[ -f "$SAMPLE" ] || target/release/attrition dem pack --particles 12000 --seed 1 \
    --out validation/dem/onset/samples/n12000
uptime | tee "$OUT/load_before.txt"
# The seeds of the committed sequences (validation/dem/sequences/n12000_offset_healed/run/tasks):
# 22.4 m/s sequence 0 and 29.0 m/s sequence 1.
RAYON_NUM_THREADS=1 target/release/examples/impact_cost run "$SAMPLE" 22.43635875231176 \
    6791897765849424158 "$IMPACTS" "$OUT/v22_s0.csv" &
RAYON_NUM_THREADS=1 target/release/examples/impact_cost run "$SAMPLE" 28.98043719415294 \
    15704403219881546207 "$IMPACTS" "$OUT/v29_s1.csv" &
wait
uptime | tee "$OUT/load_after.txt"
target/release/examples/impact_cost report "$OUT" "$OUT/v22_s0.csv" "$OUT/v29_s1.csv"
