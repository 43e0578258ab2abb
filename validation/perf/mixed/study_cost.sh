#!/usr/bin/env bash
# Issue 25 item 4: what the mixed-precision step buys a study. One impact sequence of the
# default model (offset + healed) at 29.0 m/s (the abrasion phase at 2,000 particles), on one
# thread, in f64 and in mixed precision, alternately:
#   N = 2,000: 400 impacts (the paper's sequence length);
#   N = 12,000: the first IMPACTS12 impacts (default 40; a whole 400-impact sequence takes hours).
# Run it on a quiet machine (nothing else running). Writes validation/perf/mixed/study_cost.csv
# (n,precision,impacts,wall_s,per_impact_s,final_m_r) from each run's sequence_summary.json.
# Usage: validation/perf/mixed/study_cost.sh [BIN]
set -euo pipefail
cd "$(dirname "$0")/../../.."
BIN=${1:-target/release/attrition}
S=validation/dem/onset/samples
OUT=${OUT:-out/perf/study_cost}
IMPACTS12=${IMPACTS12:-40}
mkdir -p "$OUT"
csv=validation/perf/mixed/study_cost.csv
echo "n,precision,impacts,wall_s,per_impact_s,final_m_r,load_before" > "$csv.tmp"
for n in 2000 12000; do
  [ -f "$S/n$n/sample.json" ] || "$BIN" dem pack --particles "$n" --seed 1 --out "$S/n$n" > /dev/null
  k=400; [ "$n" = 12000 ] && k=$IMPACTS12
  for prec in f64 mixed; do
    params=validation/dem/variants/offset_healed.toml
    [ "$prec" = mixed ] && params=validation/perf/mixed/offset_healed_mixed.toml
    d="$OUT/n${n}_$prec"
    rm -rf "$d"
    load=$(cut -d' ' -f1 /proc/loadavg)
    t0=$(date +%s.%N)
    "$BIN" dem sequence --sample "$S/n$n/sample.json" --params "$params" --v0 28.98043719415294 \
      --impacts "$k" --seed 1 --threads 1 --out "$d" > "$d.log" 2>&1
    t1=$(date +%s.%N)
    python3 - "$d" "$n" "$prec" "$k" "$t0" "$t1" "$load" >> "$csv.tmp" <<'PY'
import json, sys
d, n, prec, k, t0, t1, load = sys.argv[1:]
s = json.load(open(f"{d}/sequence_summary.json"))
wall = float(t1) - float(t0)
print(f"{n},{prec},{s['impacts']},{wall:.1f},{wall / s['impacts']:.3f},{s['final_row']['m_r']:.6f},{load}")
PY
  done
done
mv "$csv.tmp" "$csv"
cat "$csv"
