#!/usr/bin/env bash
# Impact sequences on the default DEM parameters (validation/dem/sequences/RESULTS.md):
#   n2000   the committed 2,000-particle packing 1 (validation/dem/phases/n2000/sample, whose
#           phase diagram gives v_f = 175 m/s), 8 log-spaced speeds 17.4-104.2 m/s
#           (0.1-0.6 v_f, abrasion and cleavage phases) x 8 sequences x N_max = 400 impacts;
#   n12000  the 12,000-particle sample (pack seed 1, packed into out/, not committed),
#           3 speeds of the n2000 grid (22.4, 37.4, 62.5 m/s) x 2 sequences x N_max = 400.
#   n2000_offset_healed, n12000_offset_healed: the same on today's default model (issue 22:
#           [beam] compressed_bending = "offset", [sequence] residue = "healed"), on the
#           samples of validation/dem/onset/samples (dem pack --seed 1 with today's packing,
#           regenerated when missing): 2,000 x the same 8 speeds x 8 x 400; 12,000 x 22.4, 29.0
#           (abrasion phase) and 48.4 m/s (above v_c) x 2 x 400.
# Every sweep is resumable: rerun the same stage after a kill (finished sequences are kept in
# DIR/tasks). Then `attrition analyze DIR` fits the scaling laws.
# Usage: validation/dem/sequences/run.sh [n2000|n12000|n2000_offset_healed|n12000_offset_healed] [BIN]
set -euo pipefail
STAGE=${1:-n2000}
BIN=${2:-target/release/attrition}
P=validation/dem/sequences
case "$STAGE" in
  n2000)
    mkdir -p "$P/n2000"
    /usr/bin/time -v "$BIN" dem sweep --sample validation/dem/phases/n2000/sample/sample.json \
      --v0-min 17.37 --v0-max 104.2 --velocities 8 --samples 8 --impacts 400 --seed 1 \
      --threads 2 --out "$P/n2000/run" 2> "$P/n2000/time.txt"
    ;;
  n12000)
    SAMPLE=out/n12000/sample
    [ -f "$SAMPLE/sample.json" ] || "$BIN" dem pack --particles 12000 --seed 1 --out "$SAMPLE" --threads 2
    mkdir -p "$P/n12000"
    /usr/bin/time -v "$BIN" dem sweep --sample "$SAMPLE/sample.json" --v0 22.43635875231176,37.433246153532224,62.45433731293654 \
      --samples 2 --impacts 400 --seed 1 --threads 2 --out "$P/n12000/run" 2> "$P/n12000/time.txt"
    ;;
  n2000_offset_healed|n12000_offset_healed)
    n=${STAGE%%_*}; n=${n#n}
    S=validation/dem/onset/samples/n$n
    [ -f "$S/sample.json" ] || "$BIN" dem pack --particles "$n" --seed 1 --out "$S" > /dev/null
    if [ "$n" = 2000 ]; then
      speeds=(--v0-min 17.37 --v0-max 104.2 --velocities 8 --samples 8)
    else
      speeds=(--v0 22.43635875231176,28.98043719415294,48.35151064848838 --samples 2)
    fi
    mkdir -p "$P/$STAGE"
    /usr/bin/time -v -o "$P/$STAGE/time.txt" "$BIN" dem sweep --sample "$S/sample.json" \
      --params validation/dem/variants/offset_healed.toml "${speeds[@]}" --impacts 400 --seed 1 \
      --threads 2 --out "$P/$STAGE/run" > "$P/$STAGE/log.txt" 2>&1
    ;;
  *) echo "unknown stage $STAGE (n2000|n12000|n2000_offset_healed|n12000_offset_healed)" >&2; exit 2 ;;
esac
