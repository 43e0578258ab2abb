#!/usr/bin/env bash
# The comparator on the committed DEM sweeps: the model before issue 22 (validation/dem/sequences/
# n2000, n12000), the flows on their default scenes run into DIR/csf and DIR/gcf; then the default
# model (n2000_offset_healed, n12000_offset_healed) against the same flow runs, with the fit of
# V = K^P (RESULTS.md §6, §7; figures/compare_n2000.png is drawn from n2000_offset_healed).
# μ* of every model by both definitions (validation/dem/sequences/RESULTS.md §1.3, pinned in
# tests/compare_regression.rs).
# Usage: validation/compare/run.sh [BIN]
set -euo pipefail
BIN=${1:-target/release/attrition}
"$BIN" compare --dem validation/dem/sequences/n2000/run --out validation/compare/n2000
"$BIN" compare --dem validation/dem/sequences/n12000/run --out validation/compare/n12000
FLOWS="--csf validation/compare/n2000/csf --gcf validation/compare/n2000/gcf"
for n in n2000 n12000; do
  # shellcheck disable=SC2086
  "$BIN" compare --dem "validation/dem/sequences/${n}_offset_healed/run" $FLOWS --fit \
    --out "validation/compare/${n}_offset_healed"
done
