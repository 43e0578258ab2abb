#!/usr/bin/env bash
# vf, then the speeds from it, the reproduction of the committed 12k sequences, v_f with the sequences' model, then the sequences (each stage resumes where it stopped).
set -euo pipefail
D=validation/dem/sequences/n12000_paper
[ -f "$D/vf/phases_summary.json" ] || "$D/run.sh" vf
[ -f "$D/speeds.txt" ] || python3 "$D/speeds.py"
[ -f "$D/repro/sweep_summary.json" ] || "$D/run.sh" repro
[ -f "$D/vf05/phases_summary.json" ] || "$D/run.sh" vf05
[ -f "$D/vf05lo/phases_summary.json" ] || "$D/run.sh" vf05lo
# issue 32 item 6 (2 x 2 x 400 at 12,000) goes before the long sequences
L=validation/dem/sequences/n12000_literal
[ -f "$L/run/sweep_summary.json" ] || "$L/run.sh"
"$D/run.sh" seq
