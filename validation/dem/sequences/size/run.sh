#!/usr/bin/env bash
# The size a scene needs (issue 32 item 5): the same two abrasion-phase speeds, 22.44 and
# 28.98 m/s (0.134 and 0.174 of the 12,000 body's v_f = 166.9 m/s), on bodies of N = 2,000,
# 4,000, 8,000 and 12,000 particles (dem pack --seed 1 each, today's default model).
# N = 2,000 and 12,000 are the committed sweeps n2000_offset_healed (8 x 400 at these speeds)
# and n12000_offset_healed (2 x 400); this script runs the two sizes between them:
#
#   seq   N = 4,000 and 8,000: 2 speeds x 2 sequences x 400 impacts (seed 1: the same task
#         indices, hence the same orientation streams as the committed sweeps), with
#         validation/dem/variants/study_mixed.toml (the default model; mixed precision gives
#         the f64 partitions impact for impact: validation/perf/RESULTS.md §10);
#   vf    v_f of N = 2,000, 4,000 and 8,000 by the peak of <m_2nd>: single impacts at 7
#         log-spaced speeds 120-240 m/s x 12 orientations (seed 2), --end partition.
#
# Every stage resumes where it stopped (finished tasks are kept in DIR/tasks).
# Usage: validation/dem/sequences/size/run.sh seq|vf [BIN]
set -euo pipefail
STAGE=${1:-seq}
BIN=${2:-target/release/attrition}
D=validation/dem/sequences/size
P=validation/dem/variants/study_mixed.toml
sample() {
  local S=validation/dem/onset/samples/n$1
  [ -f "$S/sample.json" ] || "$BIN" dem pack --particles "$1" --seed 1 --out "$S" > /dev/null
  echo "$S/sample.json"
}
case "$STAGE" in
  seq)
    for n in 4000 8000; do
      S=$(sample $n)
      /usr/bin/time -a -v -o "$D/n$n.time" "$BIN" dem sweep --sample "$S" --params "$P" \
        --v0 22.43635875231176,28.98043719415294 --sequences 2 --impacts 400 --seed 1 \
        --threads 2 --out "$D/n$n" >> "$D/n$n.log" 2>&1
    done
    ;;
  vf)
    for n in 4000 8000 2000; do
      S=$(sample $n)
      /usr/bin/time -a -v -o "$D/vf_n$n.time" "$BIN" dem phases --sample "$S" --params "$P" \
        --v0-min 120 --v0-max 240 --velocities 7 --orientations 12 --seed 2 --end partition \
        --threads 2 --out "$D/vf_n$n" >> "$D/vf_n$n.log" 2>&1
    done
    ;;
  *) echo "unknown stage $STAGE (seq|vf)" >&2; exit 2 ;;
esac
