#!/usr/bin/env bash
# Issue 32 item 4: the comparison inside the abrasion phase at the paper's size, on the study
# validation/dem/sequences/n12000_paper/run (12,000 particles, 10 speeds x 8 sequences x 800
# impacts). While the sweep runs, its finished sequences (`--partial`; a speed with fewer than
# two is left out); once it has merged, its sequences.csv. The flows are the committed default
# scenes of validation/compare/n2000. With the fit of V = K^P. RESULTS.md §8.
# Usage: validation/compare/n12000_paper.sh [BIN]
set -euo pipefail
BIN=${1:-target/release/attrition}
RUN=validation/dem/sequences/n12000_paper/run
PARTIAL=""
[ -f "$RUN/sequences.csv" ] || PARTIAL="--partial"
# shellcheck disable=SC2086
"$BIN" compare --dem "$RUN" $PARTIAL --csf validation/compare/n2000/csf \
  --gcf validation/compare/n2000/gcf --fit --out validation/compare/n12000_paper
