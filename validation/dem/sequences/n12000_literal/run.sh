#!/usr/bin/env bash
# Table 1's strength (issue 32 item 6): the literal signed breaking rule, which calibrates to
# sigma_c = 104 MPa (Table 1: 110 ± 15; validation/dem/RESULTS.md §4b), in sequences at the
# paper's size, beside the default model (offset, > 369 MPa) on the same body, speeds, sequence
# count and seed as the committed validation/dem/sequences/n12000_offset_healed (22.44 and
# 28.98 m/s, 2 x 400, seed 1: the same task indices, hence the same orientation streams).
# Model: validation/dem/variants/literal_mixed.toml (literal rule, healed residue, mixed
# precision). Resumable: rerun after a kill (finished sequences are kept in run/tasks).
# Stage `low` (after the first showed no levelling residue at 0.145 and 0.187 v_f: the literal
# body is ground to 1.6 % and 0.15 % in 400 impacts): 22.44/sqrt(2) = 15.86 m/s (0.10 v_f, the
# bottom of the paper's range), 2 x 400, same seed and model, into run_low/.
# Usage: validation/dem/sequences/n12000_literal/run.sh [main|low] [BIN]
set -euo pipefail
STAGE=${1:-main}
BIN=${2:-target/release/attrition}
D=validation/dem/sequences/n12000_literal
S=validation/dem/onset/samples/n12000
[ -f "$S/sample.json" ] || "$BIN" dem pack --particles 12000 --seed 1 --out "$S" > /dev/null
if [ "$STAGE" = low ]; then
  /usr/bin/time -a -v -o "$D/time_low.txt" "$BIN" dem sweep --sample "$S/sample.json" \
    --params validation/dem/variants/literal_mixed.toml \
    --v0 15.864901418893792 --sequences 2 --impacts 400 --seed 1 --threads "${THREADS:-2}" \
    --out "$D/run_low" >> "$D/log_low.txt" 2>&1
  exit 0
fi
/usr/bin/time -a -v -o "$D/time.txt" "$BIN" dem sweep --sample "$S/sample.json" \
  --params validation/dem/variants/literal_mixed.toml \
  --v0 22.43635875231176,28.98043719415294 --sequences 2 --impacts 400 --seed 1 --threads 2 \
  --out "$D/run" >> "$D/log.txt" 2>&1
