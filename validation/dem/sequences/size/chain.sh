#!/usr/bin/env bash
# The sequences, then the v_f refinements (each resumes where it stopped).
set -euo pipefail
D=validation/dem/sequences/size
"$D/run.sh" seq
"$D/run.sh" vf
