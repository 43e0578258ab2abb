#!/usr/bin/env bash
# Calibration sweep of the DEM solid against Table 1 (E = 7.4 ± 0.5 GPa, ν = 0.2, 110 MPa):
# virtual uniaxial compression (`attrition dem compress`) of random packings
# (`attrition dem pack`) while sweeping beam.radius_factor and beam.poisson, plus checks of
# the strain rate, the beam damping and the sample's aspect ratio. One CSV row per run:
#   validation/dem/calibration/sweep.csv   radius_factor × beam_poisson, seeds 1 and 2
#   validation/dem/calibration/checks.csv  strain rate and beam damping at fixed beams, and
#                                          E^b = 3 GPa with the particle section, and a nearly
#                                          central-force network (r_b = 0.3 r, E^b = 49.2 GPa),
#                                          and a packing at solid fraction 0.60
#   validation/dem/calibration/tall.csv    a tall sample (height = 2 × width, x and z of a
#                                          2.4:1.2:1.2 packing swapped) against the squat default
#   validation/dem/calibration/big.csv     N = 12,000 at rf = 0.76, 0.8, 0.78 and the tall
#                                          rf = 0.62, E^b = 10.8 GPa fit (stages big, bigfit; not in
#                                          the default set; ~2 min each)
#   validation/dem/calibration/presets.csv the named presets (`--preset table1|calibrated`)
#                                          with `dem compress`'s own samples (`--sample-shape
#                                          tall`, 1:1:2, the default, and `impact`, the squat
#                                          1.4:1.2:1.0 body), N = 2,000 seeds 1, 2 (stage
#                                          presets) and N = 12,000 seed 1 (stage presetsbig,
#                                          ~2-4 min each); the stress-strain curves of the
#                                          N = 2,000 seed-1 runs are copied to curves/
# then figures/dem_calibration.png from sweep.csv (and tall.csv) alone, and
# figures/dem_stress_strain.png from curves/ (stage plotss).
# Run from the repository root: bash validation/dem/calibration/run.sh [stage ...]
# Stages (default: rf nu checks seed2 rec eb tall cf tallcf tallfit phi plot; add big bigfit for
# N = 12,000; the presets: presets presetsbig plotss).
# Each compression is ~10-60 s at N = 2,000 on the loaded 2-core machine; the default set
# ~15 min. Rows are appended: delete the CSVs first to regenerate from scratch.
set -euo pipefail
DIR=validation/dem/calibration
WORK=${WORK:-out/calibration}
BIN=target/release/attrition
HEADER="radius_factor,beam_poisson,seed,E_GPa,nu,strength_MPa,peak_strain,dt,dt_crit,wall_s,strain_rate,beam_damping,particles,beams_per_particle,solid_fraction,height_over_width,beam_modulus_GPa"
cargo build --release --quiet
mkdir -p "$WORK"

sample() { # N seed -> directory of the packed (default 1.4:1.2:1.0, loaded along the short z) sample
  local d="$WORK/pack_n$1_s$2"
  [ -f "$d/sample.json" ] || nice "$BIN" dem pack --particles "$1" --seed "$2" --out "$d" >/dev/null
  echo "$d"
}

phi_sample() { # N seed solid_fraction -> directory of a default-box sample at another solid fraction
  local d="$WORK/pack_n$1_s$2_phi$3"
  [ -f "$d/sample.json" ] || nice "$BIN" dem pack --particles "$1" --seed "$2" --solid-fraction "$3" --out "$d" >/dev/null
  echo "$d"
}

tall_sample() { # N seed -> directory of a 1.2:1.2:2.4 sample (x and z of a 2.4:1.2:1.2 packing swapped)
  local d="$WORK/tall_n$1_s$2"
  if [ ! -f "$d/sample.json" ]; then
    nice "$BIN" dem pack --particles "$1" --seed "$2" --sides 2.4,1.2,1.2 --out "$d" >/dev/null
    jq -c '.box_sides |= [.[2], .[1], .[0]] | .positions |= map([.[2], .[1], .[0]])' \
      "$d/sample.json" > "$d/tall.json"
    mv "$d/tall.json" "$d/sample.json"
  fi
  echo "$d"
}

run() { # csv sample_dir rf nu_b seed rate damping [beam_modulus_Pa]
  local csv=$1 pk=$2 rf=$3 nub=$4 seed=$5 rate=$6 damp=$7 eb=${8:-6e9}
  local out; out="$WORK/$(basename "$pk")_rf${rf}_nub${nub}_rate${rate}_damp${damp}_eb${eb}"
  mkdir -p "$out"
  printf '[beam]\nradius_factor = %s\npoisson = %s\nmodulus = %s\n' "$rf" "$nub" "$eb" > "$out/in.toml"
  local t0 t1; t0=$(date +%s.%N)
  nice "$BIN" dem compress --sample "$pk/sample.json" --params "$out/in.toml" \
    --strain-rate "$rate" --beam-damping "$damp" --out "$out" >/dev/null
  t1=$(date +%s.%N)
  [ -f "$csv" ] || echo "$HEADER" > "$csv"
  jq -r --arg rf "$rf" --arg nub "$nub" --arg seed "$seed" --arg damp "$damp" --arg eb "$eb" \
     --arg wall "$(echo "$t1 - $t0" | bc)" --slurpfile pk "$pk/sample_summary.json" \
     --slurpfile s "$pk/sample.json" \
    '[$rf, $nub, $seed, .youngs_modulus_gpa, .poisson_ratio, .strength_mpa, .strain_at_peak,
      .dt, .dt_critical, ($wall|tonumber), .strain_rate, $damp, .particles,
      .beams_per_particle, $pk[0].solid_fraction_net,
      ($s[0].box_sides[2] / (($s[0].box_sides[0] * $s[0].box_sides[1]) | sqrt)), (($eb|tonumber) / 1e9)] | @csv' \
    "$out/compress_summary.json" | tr -d '"' >> "$csv"
  tail -n 1 "$csv"
}

PHEADER="preset,sample_shape,particles,seed,height_over_width,E_GPa,nu,strength_MPa,peak_strain,dt,dt_crit,beams_per_particle,steps,wall_s,cpu_s"
preset_run() { # preset shape N seed -> one row of presets.csv (the test packs its own sample)
  local pr=$1 sh=$2 n=$3 seed=$4 csv=$DIR/presets.csv
  local out="$WORK/preset_${pr}_${sh}_n${n}_s${seed}"
  mkdir -p "$out"
  local t0 t1; t0=$(date +%s.%N)
  /usr/bin/time -f '%U %S' -o "$out/time.txt" nice "$BIN" dem compress --preset "$pr" \
    --sample-shape "$sh" --particles "$n" --seed "$seed" --out "$out" >/dev/null
  t1=$(date +%s.%N)
  local cpu; cpu=$(awk '{print $1 + $2}' "$out/time.txt")
  [ -f "$csv" ] || echo "$PHEADER" > "$csv"
  jq -r --arg pr "$pr" --arg sh "$sh" --arg seed "$seed" --arg wall "$(echo "$t1 - $t0" | bc)" \
     --arg cpu "$cpu" \
    '[$pr, $sh, .particles, ($seed|tonumber), .height_over_width, .youngs_modulus_gpa,
      .poisson_ratio, .strength_mpa, .strain_at_peak, .dt, .dt_critical, .beams_per_particle,
      .steps, ($wall|tonumber), ($cpu|tonumber)] | @csv' \
    "$out/compress_summary.json" | tr -d '"' >> "$csv"
  if [ "$n" = 2000 ] && [ "$seed" = 1 ]; then
    mkdir -p "$DIR/curves"
    cp "$out/compress.csv" "$DIR/curves/${pr}_${sh}.csv"
  fi
  tail -n 1 "$csv"
}

STAGES=${*:-rf nu checks seed2 rec eb tall cf tallcf tallfit phi plot}
for st in $STAGES; do
  case $st in
    rf)     for rf in 0.5 0.6 0.7 0.8 1.0; do run $DIR/sweep.csv "$(sample 2000 1)" $rf 0.3 1 20 0.1; done ;;
    nu)     for rf in 0.7 1.0; do for nub in 0.2 0.49; do
              run $DIR/sweep.csv "$(sample 2000 1)" $rf $nub 1 20 0.1; done; done ;;
    checks) run $DIR/checks.csv "$(sample 2000 1)" 0.7 0.3 1 40 0.1
            run $DIR/checks.csv "$(sample 2000 1)" 0.7 0.3 1 20 0.3 ;;
    seed2)  for rf in 0.6 0.7 0.8 1.0; do run $DIR/sweep.csv "$(sample 2000 2)" $rf 0.3 2 20 0.1; done ;;
    rec)    for s in 1 2; do run $DIR/sweep.csv "$(sample 2000 $s)" 0.76 0.3 $s 20 0.1; done ;;
    eb)     run $DIR/checks.csv "$(sample 2000 1)" 1.0 0.3 1 20 0.1 3e9 ;;
    cf)     run $DIR/checks.csv "$(sample 2000 1)" 0.3 0.3 1 20 0.1 4.92e10 ;;
    tall)   for rf in 1.0 0.76; do run $DIR/tall.csv "$(tall_sample 2000 1)" $rf 0.3 1 20 0.1; done ;;
    tallcf) run $DIR/tall.csv "$(tall_sample 2000 1)" 0.3 0.3 1 20 0.1 4.92e10 ;;
    tallfit) run $DIR/tall.csv "$(tall_sample 2000 1)" 0.62 0.3 1 20 0.1 1.08e10
             run $DIR/tall.csv "$(tall_sample 2000 2)" 0.62 0.3 2 20 0.1 1.08e10
             run $DIR/checks.csv "$(sample 2000 1)" 0.62 0.3 1 20 0.1 1.08e10 ;;
    phi)    run $DIR/checks.csv "$(phi_sample 2000 1 0.60)" 0.76 0.3 1 20 0.1 ;;
    bigfit) run $DIR/big.csv "$(tall_sample 12000 1)" 0.62 0.3 1 20 0.1 1.08e10 ;;
    big)    for rf in ${RF_BIG:-0.76 0.8 0.78}; do run $DIR/big.csv "$(sample 12000 1)" $rf 0.3 1 20 0.1; done ;;
    presets) for seed in 1 2; do for pr in table1 calibrated; do for sh in tall impact; do
               preset_run $pr $sh 2000 $seed; done; done; done ;;
    presetsbig) for pr in calibrated table1; do preset_run $pr tall 12000 1; done
                preset_run calibrated impact 12000 1 ;;
    plotss) cargo run --release --quiet -- figures --only dem_stress_strain.png ;;
    plot)   cargo run --release --quiet -- figures --only dem_calibration ;;
    *) echo "unknown stage $st" >&2; exit 2 ;;
  esac
done
