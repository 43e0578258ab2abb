#!/usr/bin/env bash
# Side-by-side speed comparison of attrition and LAMMPS BPM on the same scene
# (validation/perf/RESULTS.md). Run from the repository root of a clone:
#
#   validation/perf/run.sh [install|samples|bench|stab|summary|all]...   (default: all)
#
#   install  cargo build --release (attrition binary, examples/perf_fixed); a virtual
#            environment out/perf/venv with lammps[mpi]==2025.7.22.4.0 (lmp, mpirun)
#   samples  attrition dem pack --particles N --seed 1 -> out/perf/nN/sample.json (kept if
#            present), exported to out/perf/nN/nN.lmpdata and coeffs.lmp (perf_fixed export)
#   bench    interleaved A/B timing, N = 12000 and 2000, 1 and 2 threads/ranks, 3 repetitions,
#            4,000 steps at dt = 2.5e-8 s, v0 = 20 m/s, load-gated -> LOGDIR/bench.jsonl
#   stab     largest stable step of each code on the resting sample (N = 2000, 0.5 m/s)
#            -> LOGDIR/stab.jsonl
#   summary  tables and validation/perf/perf_summary.json (summarize.py)
#
# LOGDIR is validation/perf/logs (committed). Environment:
#   QUICK=1      smoke test: 200 steps, 1 repetition, a short stability scan; everything
#                goes to out/perf/quick/ (the numbers mean nothing)
#   NICE         command prefix of every build and run (default "nice -n 19"; NICE= for none)
#   PRESET       attrition parameter preset (default paper; table1-beams)
#   BINS=16 | PER_BEAM=1   LAMMPS bond types: length bins (default 16) or one per beam
#   NS="12000 2000", REPS=3, STEPS=4000, DT=2.5e-8, V0=20, STAB_N=2000, STAB_STEPS=4000
#   GATE_MAX_WAIT  seconds the load gate waits for a quiet machine before each run (1800;
#                QUICK: 60), then runs anyway and records gate_passed = false
#   CARGO_TARGET_DIR  where cargo builds (default target/)
set -euo pipefail

cd "$(git rev-parse --show-toplevel 2>/dev/null || pwd)"
[ -f Cargo.toml ] && [ -f validation/perf/in.fixed.lmp ] || { echo "run from the attrition repository root" >&2; exit 1; }

NICE=${NICE-nice -n 19}
export NICE
export PRESET=${PRESET:-paper}
TARGET=${CARGO_TARGET_DIR:-target}
BIN=$TARGET/release/attrition
PERF=$TARGET/release/examples/perf_fixed
export PERF_BIN=$PERF
WORK=out/perf
VENV=$WORK/venv
export PERF_WORK=$WORK PERF_VENV=$VENV
LAMMPS_PIP='lammps[mpi]==2025.7.22.4.0'
NS=${NS:-12000 2000}
STAB_N=${STAB_N:-2000}
if [ "${QUICK:-0}" = 1 ]; then
  REPS=${REPS:-1}; STEPS=${STEPS:-200}; STAB_STEPS=${STAB_STEPS:-200}
  LOGDIR=$WORK/quick/logs; SUMMARY=$WORK/quick/perf_summary.json; TABLES=$WORK/quick/summary_tables.md
  GATE_MAX_WAIT=${GATE_MAX_WAIT:-60}
  STAB_ARGS=(--attr-factors 1.0,1.05 --lammps-dts 2.5e-8,5e-8 --refine 0)
else
  REPS=${REPS:-3}; STEPS=${STEPS:-4000}; STAB_STEPS=${STAB_STEPS:-4000}
  LOGDIR=validation/perf/logs; SUMMARY=validation/perf/perf_summary.json; TABLES=validation/perf/summary_tables.md
  GATE_MAX_WAIT=${GATE_MAX_WAIT:-1800}
  STAB_ARGS=()
fi
DT=${DT:-2.5e-8}
V0=${V0:-20}

install() {
  echo "== build"
  $NICE cargo build --release --bin attrition --example perf_fixed
  echo "== LAMMPS ($LAMMPS_PIP) in $VENV"
  if [ ! -x "$VENV/bin/python" ]; then
    python3 -m venv "$VENV"
  fi
  if ! "$VENV/bin/pip" show lammps 2>/dev/null | grep -q '^Version: 2025.7.22.4.0$'; then
    $NICE "$VENV/bin/pip" install --disable-pip-version-check -q "$LAMMPS_PIP"
  fi
  for x in lmp mpirun; do
    [ -x "$VENV/bin/$x" ] || { echo "$VENV/bin/$x missing after pip install" >&2; exit 1; }
  done
  grep -qw BPM <<<"$("$VENV/bin/lmp" -h)" || { echo "this lmp has no BPM package" >&2; exit 1; }
  "$VENV/bin/pip" list --format=freeze --disable-pip-version-check | grep -Ei '^(lammps|mpich)'
}

samples() {
  for n in $(printf '%s\n' $NS $STAB_N | sort -un); do
    d=$WORK/n$n
    if [ ! -f "$d/sample.json" ]; then
      echo "== pack N = $n"
      $NICE "$BIN" dem pack --particles "$n" --seed 1 --out "$d"
    fi
    echo "== export N = $n (preset $PRESET)"
    if [ "${PER_BEAM:-0}" = 1 ]; then bt=(--per-beam); else bt=(--bins "${BINS:-16}"); fi
    $NICE "$PERF" export "$d/sample.json" "$d/n$n.lmpdata" "$d/coeffs.lmp" --preset "$PRESET" "${bt[@]}" \
      | tee "$d/export.json"
  done
}

bench() {
  echo "== bench -> $LOGDIR/bench.jsonl"
  python3 validation/perf/bench.py bench --out "$LOGDIR" --ns "$(echo $NS | tr ' ' ,)" \
    --reps "$REPS" --steps "$STEPS" --dt "$DT" --v0 "$V0" --gate-max-wait "$GATE_MAX_WAIT"
}

stab() {
  echo "== stability -> $LOGDIR/stab.jsonl"
  python3 validation/perf/bench.py stab --out "$LOGDIR" --n "$STAB_N" --steps "$STAB_STEPS" \
    --v0 0.5 --gate-max-wait "$GATE_MAX_WAIT" "${STAB_ARGS[@]}"
}

summary() {
  echo "== summary -> $SUMMARY"
  python3 validation/perf/summarize.py "$LOGDIR" "$SUMMARY" "$TABLES"
}

stages=("$@")
[ ${#stages[@]} -eq 0 ] && stages=(all)
for s in "${stages[@]}"; do
  case $s in
    install|samples|bench|stab|summary) $s ;;
    all) install; samples; bench; stab; summary ;;
    *) echo "unknown stage $s (install|samples|bench|stab|summary|all)" >&2; exit 1 ;;
  esac
done
