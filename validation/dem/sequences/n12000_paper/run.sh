#!/usr/bin/env bash
# The paper's study at the paper's size (issue 32 item 2): N = 12,000 (dem pack --seed 1, the
# sample of validation/dem/onset/samples/n12000, fingerprint c7966fffb715a2f8), today's default
# model (offset + healed) with the measured speed knobs of validation/dem/variants/study_fast.toml
# (mixed precision, dt 0.8 of critical: validation/perf/impact_cost.json).
#
#   vf     single impacts 150-300 m/s (7 log-spaced speeds, ratio 1.12) x 12 orientations
#          (seed 2, independent of the committed grid's seed 1) around the peak of m_2nd found
#          by the committed grid (validation/dem/onset/offset/phases/n12000: 207 ± 49 m/s);
#          --end partition (validation/perf/RESULTS.md §10).
#   repro  the committed n12000_offset_healed sequences at 22.4 and 29.0 m/s (2 x 400, seed 1:
#          the same task indices, hence the same orientations) rerun with study_fast.toml, to
#          check that the speed knobs reproduce their m_r(N) (issue 32 item 1).
#   seq    the sequences (speeds from v_f; see RESULTS.md here), 8 per speed, 800 impacts.
#
# Every stage is resumable: rerun it after a kill (finished tasks are kept in DIR/tasks).
#   vf05   v_f again with study_mixed.toml (the sequences' model), 24 orientations per speed.
#   vf05lo 119.1 and 133.6 m/s with the same model and orientations (vf05's peak sat at 150).
#   vf05all the CLI's v_f of vf05 + vf05lo pooled into one 9-speed grid (24 impacts rerun).
# Usage: validation/dem/sequences/n12000_paper/run.sh vf|vf05|vf05lo|vf05all|repro|seq [BIN]
set -euo pipefail
STAGE=${1:-vf}
BIN=${2:-target/release/attrition}
D=validation/dem/sequences/n12000_paper
S=validation/dem/onset/samples/n12000
[ -f "$S/sample.json" ] || "$BIN" dem pack --particles 12000 --seed 1 --out "$S" > /dev/null
P=validation/dem/variants/study_fast.toml
case "$STAGE" in
  vf)
    /usr/bin/time -v -o "$D/vf_time.txt" "$BIN" dem phases --sample "$S/sample.json" --params "$P" \
      --v0-min 150 --v0-max 300 --velocities 7 --orientations 12 --seed 2 --end partition \
      --threads 2 --out "$D/vf" > "$D/vf_log.txt" 2>&1
    ;;
  vf05)
    # v_f again with the sequences' own model (study_mixed.toml: dt 0.5 of critical, mixed):
    # the same 7 speeds and seed as `vf` (so orientations 0-11 are paired with it), 24
    # orientations per speed for the <= 5 % of issue 32 item 2 (12 gave 6.2 %).
    /usr/bin/time -a -v -o "$D/vf05_time.txt" "$BIN" dem phases --sample "$S/sample.json" \
      --params validation/dem/variants/study_mixed.toml \
      --v0-min 150 --v0-max 300 --velocities 7 --orientations 24 --seed 2 --end partition \
      --threads 2 --out "$D/vf05" >> "$D/vf05_log.txt" 2>&1
    ;;
  vf05lo)
    # vf05 put the peak of <m_2nd> at its lowest speed (RESULTS §1b): the two speeds below it on
    # the same log spacing (ratio 2^(1/6)) and the same 24 orientations (seed 2).
    /usr/bin/time -a -v -o "$D/vf05lo_time.txt" "$BIN" dem phases --sample "$S/sample.json" \
      --params validation/dem/variants/study_mixed.toml \
      --v0-min 119.0551 --v0-max 133.6358 --velocities 2 --orientations 24 --seed 2 --end partition \
      --threads 2 --out "$D/vf05lo" >> "$D/vf05lo_log.txt" 2>&1
    ;;
  vf05all)
    # The CLI's own v_f of the pooled grid: 9 speeds 119.0551-300 m/s on the log spacing 2^(1/6)
    # (vf05lo's upper speed, 133.6358, is 0.001 m/s off that grid, so its 24 impacts are run
    # again at 133.6348; the other 192 are vf05's and vf05lo's task files, same seed and model).
    mkdir -p "$D/vf05all/tasks"
    [ -f "$D/vf05all/params.toml" ] || { cp -n "$D"/vf05/tasks/*.json "$D/vf05all/tasks/";
      cp -n "$D"/vf05lo/tasks/v0_1.190551e2_*.json "$D/vf05all/tasks/"; }
    /usr/bin/time -a -v -o "$D/vf05all_time.txt" "$BIN" dem phases --sample "$S/sample.json" \
      --params validation/dem/variants/study_mixed.toml \
      --v0-min 119.0551 --v0-max 300 --velocities 9 --orientations 24 --seed 2 --end partition \
      --threads "${THREADS:-2}" --out "$D/vf05all" >> "$D/vf05all_log.txt" 2>&1
    ;;
  repro)
    /usr/bin/time -a -v -o "$D/repro_time.txt" "$BIN" dem sweep --sample "$S/sample.json" --params "$P" \
      --v0 22.43635875231176,28.98043719415294 --sequences 2 --impacts 400 --seed 1 --threads 2 \
      --out "$D/repro" >> "$D/repro_log.txt" 2>&1
    ;;
  seq)
    # Since 2026-12-25 06:00 UTC the sequences run with study_mixed.toml (dt 0.5 of critical,
    # mixed precision): the step 0.8 of study_fast.toml lowered the loss per impact by
    # 5.8 % ± 2.7 % (validation/perf/impact_cost/dt_check). Its first sequences are in run_fast/.
    P=validation/dem/variants/study_mixed.toml
    SPEEDS=$(cat "$D/speeds.txt")
    /usr/bin/time -a -v -o "$D/seq_time.txt" "$BIN" dem sweep --sample "$S/sample.json" --params "$P" \
      --v0 "$SPEEDS" --sequences 8 --impacts 800 --seed 1 --threads 2 --out "$D/run" \
      >> "$D/seq_log.txt" 2>&1
    ;;
  *) echo "unknown stage $STAGE (vf|vf05|vf05lo|vf05all|repro|seq)" >&2; exit 2 ;;
esac
