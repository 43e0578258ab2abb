#!/usr/bin/env bash
# The onset screen of issue 22 for one model variant: v_a and v_f at N = 300, 1,000, 2,000
# (8 orientations each; N = 12,000 with SIZES="300 1000 2000 12000"), then the short sequence
# screen (3 speeds x 4 sequences x 200 impacts at N = 2,000), then `attrition dem onset`,
# which fits v_a ~ N^-kappa for every reading of v_a and writes onset_summary.json.
#
#   validation/dem/onset/run.sh VARIANT          # VARIANT: a file validation/dem/variants/VARIANT.toml
#
# A variant of the beam network is a property of the sample, not of the parameter file: a
# file validation/dem/variants/VARIANT.pack holds extra `dem pack` flags (e.g.
# `--beam-cutoff 1.5`), and its samples are packed into samples/VARIANT/nN.
#
# Outputs under validation/dem/onset/VARIANT/ (phases/nN, sequences/, onset_summary.json).
# Resumable: every phase and sweep run resumes from its task files; rerun the same command.
# Environment: BIN (default target/release/attrition), THREADS (2), SIZES, SKIP_SEQ=1,
# PHASES_FLAGS (extra `dem phases` flags, e.g. "--max-steps 2000000": a study stopped by the
# step cap resumes with a larger one), PAPER_READING (the reading of v_a taken as the paper's,
# default loss_0.3pct: RESULTS.md §3, §7). The sequence screen, when it has run, enters the
# onset summary.
set -euo pipefail
cd "$(dirname "$0")/../../.."
v=${1:?usage: run.sh VARIANT}
bin=${BIN:-target/release/attrition}
threads=${THREADS:-2}
sizes=${SIZES:-"300 1000 2000"}
params=validation/dem/variants/$v.toml
out=validation/dem/onset/$v
samples=validation/dem/onset/samples
pack_flags=""
if [ -f "validation/dem/variants/$v.pack" ]; then
  pack_flags=$(grep -v '^#' "validation/dem/variants/$v.pack" | tr '\n' ' ')
  samples=$samples/$v
fi
mkdir -p "$out/phases" "$samples"
for n in $sizes; do
  [ -f "$samples/n$n/sample.json" ] || "$bin" dem pack --particles "$n" --seed 1 $pack_flags --out "$samples/n$n" > /dev/null
  "$bin" dem phases --sample "$samples/n$n/sample.json" --params "$params" \
    --v0-min 2 --v0-max 400 --velocities 10 --samples 8 --va-tolerance 0.03 --seed 1 \
    ${PHASES_FLAGS:-} --threads "$threads" --out "$out/phases/n$n" > "$out/phases/n$n.log" 2>&1
done
if [ -z "${SKIP_SEQ:-}" ]; then
  [ -f "$samples/n2000/sample.json" ] || "$bin" dem pack --particles 2000 --seed 1 $pack_flags --out "$samples/n2000" > /dev/null
  "$bin" dem sweep --sample "$samples/n2000/sample.json" --params "$params" \
    --v0 22.4,29,37.4 --samples 4 --impacts 200 --seed 1 --threads "$threads" \
    --out "$out/sequences" > "$out/sequences.log" 2>&1
fi
runs=$(for n in $sizes; do printf '%s,' "$out/phases/n$n"; done)
seq_flags=()
[ -f "$out/sequences/sequences.csv" ] && seq_flags=(--sequences "$out/sequences")
if "$bin" dem onset --help > /dev/null 2>&1; then
  "$bin" dem onset --runs "${runs%,}" --variant "$v" --paper-reading "${PAPER_READING:-loss_0.3pct}" \
    "${seq_flags[@]}" --out "$out"
fi
