#!/bin/bash
# attrition on a Slurm cluster: one array task per shard of a sweep (`dem sweep` or `dem phases`).
# Copy this file (and merge.sbatch) next to your sample, edit the settings below, then:
#
#   dem sweep:   J=$(sbatch --parsable --array=0-63 sweep.sbatch)
#                sbatch --dependency=afterok:$J merge.sbatch
#
#   dem phases:  (its onset bisections wait for the whole grid: run the array twice; the
#                second pass skips the finished grid impacts and bisects)
#                J1=$(sbatch --parsable --array=0-63 --export=ALL,CMD=phases sweep.sbatch)
#                J2=$(sbatch --parsable --array=0-63 --export=ALL,CMD=phases --dependency=afterok:$J1 sweep.sbatch)
#                sbatch --export=ALL,CMD=phases --dependency=afterok:$J2 merge.sbatch
#
# The --array range must be 0..SHARDS-1 (SHARDS below; an array of another size leaves
# shards out, and the merge names them).
#
# Resume: every finished task (a sequence of `dem sweep`, an impact or a bisection of
# `dem phases`) is one file in OUT/tasks, written atomically, and a shard skips the tasks whose
# file is there. After a time-out, a node failure or an `scancel`, resubmit the same array, or
# only the indices that did not finish (`sbatch --array=3,17 sweep.sbatch`): nothing is run
# twice and only the tasks in flight are lost. `merge.sbatch` (`--shard merge`) runs nothing:
# it writes the merged files, or fails naming the missing tasks and the shard indices that
# own them (from OUT/shards/I_of_N.toml, which each shard writes), e.g.
#   missing 2 of 64 sequences, owned by shards 1/4 (of --shard i/4): shard 1/4 started its
#   sequences tasks and did not finish (host node07, job 4711_1); resubmit those indices
#   (sbatch --array=1); missing tasks: ...
# A merged afterok dependency never starts when an array task failed: resubmit the missing
# indices, then merge.sbatch again. Shards of other flags, another sample or another --seed
# are refused by name (`seed: was 5, now 4`, `sample_fingerprint: ...`).
#
# Results do not depend on the shard count, the thread count or the order tasks run in: the
# merged CSV files are byte-identical to one unsharded run (validation/cluster/RESULTS.md).
#
#SBATCH --job-name=attrition
#SBATCH --array=0-63
#SBATCH --cpus-per-task=1
#SBATCH --time=24:00:00
#SBATCH --output=slurm-%x-%A_%a.out

set -euo pipefail

# ---- settings (environment variables override them, e.g. sbatch --export=ALL,CMD=phases) ----
# The attrition binary (cargo build --release; target/release/attrition).
ATTRITION=${ATTRITION:-attrition}
# sweep | phases
CMD=${CMD:-sweep}
# Number of shards = the size of the --array range.
SHARDS=${SHARDS:-64}
# The output directory, on a file system every node sees. One directory per sweep.
OUT=${OUT:-$PWD/out/$CMD}
# The flags of the sweep: identical for every shard, for every resubmission and for the merge.
# (Split on spaces: no spaces in paths.)
if [ "$CMD" = sweep ]; then
    ARGS=${ARGS:-"--sample sample.json --v0-min 17.4 --v0-max 104.2 --velocities 60 --samples 20 --impacts 400 --seed 1"}
else
    ARGS=${ARGS:-"--sample sample.json --v0-min 3 --v0-max 400 --velocities 16 --samples 32 --seed 1"}
fi
# ---- end of settings ----

if [ -n "${SHARD:-}" ]; then
    :   # set by merge.sbatch: SHARD=merge
elif [ -n "${SLURM_ARRAY_TASK_ID:-}" ]; then
    SHARD=$SLURM_ARRAY_TASK_ID/$SHARDS
else
    echo "sweep.sbatch: submit it as an array (sbatch --array=0-$((SHARDS - 1)) sweep.sbatch)" >&2
    exit 2
fi
task=${SLURM_ARRAY_JOB_ID:+ (${SLURM_ARRAY_JOB_ID}_${SLURM_ARRAY_TASK_ID})}
echo "$(date -Is) $(hostname -s) job ${SLURM_JOB_ID:-?}$task: attrition dem $CMD --shard $SHARD --out $OUT"

# scancel and time-outs send SIGTERM, which ends attrition without removing its lock on OUT.
# Remove it here once attrition is gone, if it is still that run's, so a resubmission on
# another node is not refused (on the same node a dead run's lock is taken over anyway).
# shellcheck disable=SC2086  # ARGS is a list of flags
"$ATTRITION" dem "$CMD" $ARGS --threads "${SLURM_CPUS_PER_TASK:-1}" --shard "$SHARD" --out "$OUT" &
pid=$!
on_term() {
    kill -TERM "$pid" 2>/dev/null || true
    wait "$pid" 2>/dev/null || true
    for lock in "$OUT"/.attrition*.lock; do
        if [ -f "$lock" ] && grep -q "^pid = $pid\$" "$lock" && grep -q "^host = \"$(cat /proc/sys/kernel/hostname)\"\$" "$lock"; then
            rm -f "$lock"
            echo "$(date -Is) terminated: removed $lock of pid $pid; resubmit --array=${SLURM_ARRAY_TASK_ID:-K} to resume"
        fi
    done
    exit 143
}
trap on_term TERM
wait "$pid"
