#!/usr/bin/env bash
# vf, then the speeds from it, then the sequences (each stage resumes where it stopped).
set -euo pipefail
D=validation/dem/sequences/n12000_paper
[ -f "$D/vf/phases_summary.json" ] || "$D/run.sh" vf
[ -f "$D/speeds.txt" ] || python3 "$D/speeds.py"
"$D/run.sh" seq
