#!/usr/bin/env bash
# The comparator on the committed DEM sweep (validation/dem/sequences/n2000), the flows on their
# default scenes run into DIR/csf and DIR/gcf; μ* of every model by both definitions
# (validation/dem/sequences/RESULTS.md §1.3, pinned in tests/compare_regression.rs).
# Usage: validation/compare/run.sh [BIN]
set -euo pipefail
BIN=${1:-target/release/attrition}
"$BIN" compare --dem validation/dem/sequences/n2000/run --out validation/compare/n2000
"$BIN" compare --dem validation/dem/sequences/n12000/run --out validation/compare/n12000
