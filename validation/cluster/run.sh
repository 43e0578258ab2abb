#!/usr/bin/env bash
# validation/cluster/run.sh — `dem sweep` and `dem phases` under a real Slurm (issue 15).
#
# Brings up a single-node Slurm on this machine (Debian's slurm-wlm and munge, installed if
# missing; one node = this host, 2 CPUs, no accounting), and stops it at the end, whatever
# happens. Then, with the job-array template validation/cluster/sweep.sbatch:
#   1. `dem sweep`: a reference run on one machine without shards; the same sweep as a job
#      array of SHARDS tasks (`--shard $SLURM_ARRAY_TASK_ID/SHARDS`), merged by merge.sbatch
#      as a dependent job; every merged file compared with the reference (cmp).
#   2. `dem phases`: the same, with the two passes the onset bisections need.
#   3. scancel: the sweep array again; one task cancelled when it has written some but not all
#      of its sequences; the merge names the missing shard; that index resubmitted alone; the
#      merge is then complete, with no task lost or duplicated, and byte-identical.
# Run as root from a clone: `bash validation/cluster/run.sh` (BIN=path/to/attrition to skip
# the build; WORK=dir for the scratch files, default /tmp/attrition-cluster). Its output goes
# to validation/cluster/run.log too.
set -euo pipefail

HERE=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
ROOT=$(cd "$HERE/../.." && pwd)
WORK=${WORK:-/tmp/attrition-cluster}
LOG=${LOG:-$HERE/run.log}
SHARDS=${SHARDS:-4}
SAMPLE=${SAMPLE:-$ROOT/validation/dem/phases/n2000/sample/sample.json}
# 2 speeds x SHARDS sequences of 20 impacts: shard K owns sequence s = K at every speed.
SWEEP_ARGS="--sample $SAMPLE --v0 30,70 --samples $SHARDS --impacts 20 --seed 1"
PHASES_ARGS="--sample $SAMPLE --v0-min 10 --v0-max 400 --velocities 6 --samples 4 --va-tolerance 0.25 --seed 1"

exec > >(tee "$LOG") 2>&1
T0=$(date +%s)
say() { echo "[$(($(date +%s) - T0)) s] $*"; }
fail() { say "FAILED: $*"; exit 1; }

[ "$(id -u)" = 0 ] || fail "run as root (it installs packages and starts the Slurm daemons)"
say "validation/cluster/run.sh on $(hostname -s), $(nproc) CPUs, $(date -Is), commit $(git -C "$ROOT" rev-parse --short HEAD 2>/dev/null || echo '?')"

# ---- packages ----
need=()
for c in sbatch slurmctld slurmd munged; do command -v "$c" >/dev/null || need=(slurm-wlm munge); done
command -v jq >/dev/null || need+=(jq)
if [ ${#need[@]} -gt 0 ]; then
    say "installing ${need[*]} (apt-get)"
    apt-get update -qq
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "${need[@]}" >/dev/null
fi
say "$(slurmd -V), munge $(munged -V 2>&1 | head -1 | awk '{print $2}')"

# ---- attrition ----
if [ -z "${BIN:-}" ]; then
    say "building attrition (cargo build --release, nice -n 19; output in $WORK/build.log)"
    mkdir -p "$WORK"
    (cd "$ROOT" && nice -n 19 cargo build --release >"$WORK/build.log" 2>&1) || { tail -20 "$WORK/build.log"; fail "cargo build"; }
    BIN=${CARGO_TARGET_DIR:-$ROOT/target}/release/attrition
fi
[ -x "$BIN" ] || fail "no binary at BIN=$BIN"
say "binary $BIN"

# ---- Slurm: munged, slurmctld, slurmd; stopped by the trap whatever happens ----
rm -rf "$WORK/slurm" "$WORK/out" "$WORK/logs"
mkdir -p "$WORK/slurm/state" "$WORK/slurm/spool" "$WORK/out" "$WORK/logs"
export SLURM_CONF=$WORK/slurm/slurm.conf
NODE=$(hostname -s)
cat >"$SLURM_CONF" <<EOF
# A single-node Slurm for validation/cluster/run.sh: this host, 2 CPUs, no accounting.
ClusterName=attrition
SlurmctldHost=$NODE
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
MpiDefault=none
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/backfill
ReturnToService=2
KillWait=10
MinJobAge=3600
StateSaveLocation=$WORK/slurm/state
SlurmdSpoolDir=$WORK/slurm/spool
SlurmctldPidFile=$WORK/slurm/slurmctld.pid
SlurmdPidFile=$WORK/slurm/slurmd.pid
SlurmctldLogFile=$WORK/slurm/slurmctld.log
SlurmdLogFile=$WORK/slurm/slurmd.log
SlurmctldPort=6817
SlurmdPort=6818
JobCompType=jobcomp/none
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
NodeName=$NODE CPUs=2 RealMemory=2000 State=UNKNOWN
PartitionName=debug Nodes=$NODE Default=YES MaxTime=INFINITE State=UP
EOF

STARTED_MUNGE=""
JOBS=()
stop_slurm() {
    set +e
    say "stopping Slurm"
    for j in "${JOBS[@]}"; do scancel "$j" 2>/dev/null; done
    for p in slurmd slurmctld; do
        f=$WORK/slurm/$p.pid
        if [ -f "$f" ]; then
            pid=$(cat "$f")
            kill "$pid" 2>/dev/null
            for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.2; done
            kill -0 "$pid" 2>/dev/null && kill -9 "$pid"
            say "  $p (pid $pid) stopped"
        fi
    done
    if [ -n "$STARTED_MUNGE" ]; then
        kill "$STARTED_MUNGE" 2>/dev/null
        for _ in $(seq 50); do kill -0 "$STARTED_MUNGE" 2>/dev/null || break; sleep 0.2; done
        say "  munged (pid $STARTED_MUNGE) stopped"
    fi
    pgrep -x slurmctld >/dev/null || pgrep -x slurmd >/dev/null && say "  warning: a slurm daemon still runs: $(pgrep -a 'slurm(ctld|d)$')"
    say "Slurm stopped"
}
trap stop_slurm EXIT
trap 'exit 130' INT TERM

if pgrep -x slurmctld >/dev/null || pgrep -x slurmd >/dev/null; then
    fail "a Slurm daemon already runs on this machine ($(pgrep -a 'slurm(ctld|d)$' | tr '\n' ' ')): stop it first"
fi
if ! munge -n 2>/dev/null | unmunge >/dev/null 2>&1; then
    [ -s /etc/munge/munge.key ] || { mungekey --create 2>/dev/null || dd if=/dev/urandom of=/etc/munge/munge.key bs=1 count=128 2>/dev/null; }
    chown munge:munge /etc/munge/munge.key && chmod 400 /etc/munge/munge.key
    mkdir -p /run/munge /var/lib/munge /var/log/munge
    chown munge:munge /run/munge /var/lib/munge /var/log/munge
    runuser -u munge -- /usr/sbin/munged
    for _ in $(seq 50); do [ -s /run/munge/munged.pid ] && break; sleep 0.1; done
    STARTED_MUNGE=$(cat /run/munge/munged.pid)
    say "munged started (pid $STARTED_MUNGE)"
fi
munge -n | unmunge | grep -q "Success" || fail "munge does not authenticate"
nice -n 19 slurmctld -f "$SLURM_CONF"
nice -n 19 slurmd -f "$SLURM_CONF"   # the jobs inherit its niceness (a shared machine)
for _ in $(seq 60); do sinfo -h -o %T 2>/dev/null | grep -q idle && break; sleep 0.5; done
sinfo -h -o %T | grep -q idle || { tail -20 "$WORK/slurm/slurmctld.log" "$WORK/slurm/slurmd.log"; fail "the node did not come up"; }
say "Slurm up: slurmctld pid $(cat "$WORK/slurm/slurmctld.pid"), slurmd pid $(cat "$WORK/slurm/slurmd.pid")"
sinfo
scontrol show node "$NODE" | grep -E "CPUTot|State" | sed 's/^ */  /'

# ---- helpers ----
SB="$HERE/sweep.sbatch"
MB="$HERE/merge.sbatch"
# The template's settings, overridden through the environment (sbatch passes it on).
export ATTRITION=$BIN SHARDS SWEEP_SBATCH=$SB
submit() { # submit ARGS… : prints the job id
    local j
    j=$(sbatch --parsable --chdir="$WORK" -o "$WORK/logs/%x-%A_%a.out" "$@")
    JOBS+=("$j")
    echo "$j"
}
wait_jobs() { # wait until job $1 (all its array tasks) has left the queue
    while [ -n "$(squeue -h -j "$1" 2>/dev/null)" ]; do sleep 1; done
}
job_states() { # one line per job or array task: id, state, exit code
    scontrol show job "$1" 2>/dev/null | tr ' ' '\n' | awk -F= '
        $1=="JobId"{if(id!="") print "  job " id ": " st " exit " ex; id=$2; at=""}
        $1=="ArrayTaskId"{id=id " (" $2 ")"} $1=="JobState"{st=$2} $1=="ExitCode"{ex=$2}
        END{if(id!="") print "  job " id ": " st " exit " ex}'
}
# Wall-clock fields (timing.csv's wall_s, the summaries' wall and CPU times, a task's
# costs[].wall_s) are the only bytes that may differ between two runs: compared without them.
strip_json() { jq -S 'del(.. | .wall_s?, .wall_seconds?, .cpu_seconds?, .impacts_run?, .impacts_per_hour?, .threads?, .impact_seconds_total?, .mean_wall_per_impact_s?)' "$1"; }
strip_timing() { awk -F, 'NR==1{for(i=1;i<=NF;i++) if($i=="wall_s") w=i} {s=""; for(i=1;i<=NF;i++) if(i!=w) s=s (s==""?"":",") $i; print s}' "$1"; }
compare() { # compare REF DIR FILES… (exact) ; then the wall-clock files and the tasks
    local ref=$1 dir=$2; shift 2
    local bad=0 f
    for f in "$@"; do
        if cmp -s "$ref/$f" "$dir/$f"; then echo "byte-identical: $f ($(wc -c <"$dir/$f") bytes)"; else echo "DIFFERENT: $f"; bad=1; fi
    done
    for f in timing.csv; do
        [ -f "$ref/$f" ] || continue
        if cmp -s <(strip_timing "$ref/$f") <(strip_timing "$dir/$f"); then echo "identical but for the wall_s column: $f"; else echo "DIFFERENT: $f"; bad=1; fi
    done
    for f in sweep_summary.json phases_summary.json; do
        [ -f "$ref/$f" ] || continue
        if cmp -s <(strip_json "$ref/$f") <(strip_json "$dir/$f"); then echo "identical but for wall/CPU time, impacts run now, threads: $f"; else echo "DIFFERENT: $f"; bad=1; fi
    done
    local nr nd exact=0 timed=0 t
    nr=$(ls "$ref/tasks" | wc -l); nd=$(ls "$dir/tasks" | wc -l)
    if [ "$(ls "$ref/tasks")" != "$(ls "$dir/tasks")" ]; then echo "DIFFERENT: the task files ($nr vs $nd)"; bad=1; fi
    for t in $(ls "$ref/tasks"); do
        if cmp -s "$ref/tasks/$t" "$dir/tasks/$t"; then exact=$((exact + 1))
        elif cmp -s <(strip_json "$ref/tasks/$t") <(strip_json "$dir/tasks/$t"); then timed=$((timed + 1))
        else echo "DIFFERENT: tasks/$t"; bad=1; fi
    done
    echo "tasks: $nd files, the same names as the reference's $nr; $exact byte-identical, $timed identical but for wall_s"
    return $bad
}
RESULT=0
expect() { # expect JOB STATE: every task of JOB ended in STATE (the cancelled one aside)
    local bad
    bad=$(job_states "$1" | grep -v " $2 exit 0:0" | grep -v "${3:-^$}" || true)
    if [ -n "$bad" ]; then echo "UNEXPECTED job states:"; echo "$bad"; RESULT=1; fi
}

# ---- 1. dem sweep ----
say "== 1. dem sweep: reference, one machine, no shards, 2 threads"
say "\$ attrition dem sweep $SWEEP_ARGS --threads 2 --out $WORK/out/sweep_ref"
nice -n 19 "$BIN" dem sweep $SWEEP_ARGS --threads 2 --out "$WORK/out/sweep_ref" 2>/dev/null
say "== 1. dem sweep: job array of $SHARDS shards, merged by a dependent job"
export CMD=sweep ARGS="$SWEEP_ARGS" OUT=$WORK/out/sweep_array
J=$(submit --array=0-$((SHARDS - 1)) "$SB")
M=$(submit --dependency=afterok:"$J" "$MB")
say "\$ sbatch --array=0-$((SHARDS - 1)) sweep.sbatch -> job $J; sbatch --dependency=afterok:$J merge.sbatch -> job $M"
squeue
wait_jobs "$J"; wait_jobs "$M"
job_states "$J"; job_states "$M"
expect "$J" COMPLETED; expect "$M" COMPLETED
say "shard records:"; for f in "$OUT"/shards/*.toml; do echo "  $(basename "$f"): $(grep -E '^(state|stage|owned|host|job) ' "$f" | tr '\n' ' ')"; done
say "merge job output:"; sed 's/^/  /' "$WORK"/logs/attrition-merge-"$M"_*.out
compare "$WORK/out/sweep_ref" "$OUT" sequences.csv sequences.png params.toml || RESULT=1
ARRAY_SWEEP=$OUT

# ---- 2. dem phases ----
say "== 2. dem phases: reference, one machine, no shards, 2 threads"
say "\$ attrition dem phases $PHASES_ARGS --threads 2 --out $WORK/out/phases_ref"
nice -n 19 "$BIN" dem phases $PHASES_ARGS --threads 2 --out "$WORK/out/phases_ref" 2>&1 | grep -v "^grid:" || true
say "== 2. dem phases: two passes of a job array of $SHARDS shards (grid, then onset bisections), merged by a dependent job"
export CMD=phases ARGS="$PHASES_ARGS" OUT=$WORK/out/phases_array
J1=$(submit --array=0-$((SHARDS - 1)) "$SB")
J2=$(submit --array=0-$((SHARDS - 1)) --dependency=afterok:"$J1" "$SB")
M=$(submit --dependency=afterok:"$J2" "$MB")
say "\$ sbatch --array=0-$((SHARDS - 1)) sweep.sbatch -> $J1; the same --dependency=afterok:$J1 -> $J2; merge.sbatch --dependency=afterok:$J2 -> $M"
wait_jobs "$J1"; wait_jobs "$J2"; wait_jobs "$M"
job_states "$J1"; job_states "$J2"; job_states "$M"
expect "$J1" COMPLETED; expect "$J2" COMPLETED; expect "$M" COMPLETED
say "merge job output:"; sed 's/^/  /' "$WORK"/logs/attrition-merge-"$M"_*.out
compare "$WORK/out/phases_ref" "$OUT" phases.csv fragment_histogram.csv phases.png params.toml || RESULT=1

# ---- 3. scancel one array task half-way, resubmit it ----
K=1
say "== 3. scancel: the sweep array again; task $K cancelled when it has written 1 of its 2 sequences"
export CMD=sweep ARGS="$SWEEP_ARGS" OUT=$WORK/out/sweep_cancel
J=$(submit --array=0-$((SHARDS - 1)) "$SB")
say "\$ sbatch --array=0-$((SHARDS - 1)) sweep.sbatch -> job $J"
mine() { ls "$OUT/tasks/" 2>/dev/null | grep -c "_s00$K.json" || true; }
for _ in $(seq 1200); do [ "$(mine)" -ge 1 ] && break; sleep 0.25; done
[ "$(mine)" = 1 ] || fail "task $K wrote $(mine) sequences before it could be cancelled"
squeue
say "\$ scancel ${J}_$K   (task $K has written $(mine) of its 2 sequences: $(ls "$OUT/tasks" | grep "_s00$K.json" | tr '\n' ' '))"
scancel "${J}_$K"
wait_jobs "$J"
job_states "$J"
expect "$J" COMPLETED "($K): CANCELLED"
say "task $K's log:"; sed 's/^/  /' "$WORK/logs/attrition-${J}_$K.out"
say "partial state: $(ls "$OUT/tasks" | wc -l) of $((2 * SHARDS)) task files; the record of shard $K/$SHARDS: $(grep -E '^(state|stage|job) ' "$OUT/shards/${K}_of_$SHARDS.toml" | tr '\n' ' ')"
say "locks left in $OUT: $(ls -A "$OUT" | grep -c '^\.attrition.*\.lock$' || true)"
say "\$ attrition dem sweep … --shard merge   (the merge names what is missing)"
if "$BIN" dem sweep $SWEEP_ARGS --shard merge --out "$OUT"; then say "the merge did not refuse"; RESULT=1; else say "(exit $?: refused, as it should)"; fi
say "\$ sbatch --array=$K sweep.sbatch   (resubmit only the cancelled index)"
J3=$(submit --array=$K "$SB")
wait_jobs "$J3"; job_states "$J3"; expect "$J3" COMPLETED
say "resubmitted task's log:"; sed 's/^/  /' "$WORK/logs/attrition-${J3}_$K.out"
say "\$ attrition dem sweep … --shard merge"
"$BIN" dem sweep $SWEEP_ARGS --shard merge --out "$OUT" || RESULT=1
say "task files: $(ls "$OUT/tasks" | wc -l) (expected $((2 * SHARDS))); sequences.csv rows: $(($(wc -l <"$OUT/sequences.csv") - 1)) (reference $(($(wc -l <"$WORK/out/sweep_ref/sequences.csv") - 1))); duplicate (v0, sample, impact) rows: $(tail -n +2 "$OUT/sequences.csv" | cut -d, -f1-3 | sort | uniq -d | wc -l)"
compare "$WORK/out/sweep_ref" "$OUT" sequences.csv sequences.png params.toml || RESULT=1

# ---- cost per impact, here ----
say "== cost per impact (N = 2,000, one CPU per array task, two tasks at once on the two cores)"
jq -r '"reference (2 threads): \(.impacts) impacts in \(.wall_seconds|floor) s wall, \(.cpu_seconds|floor) s CPU, sum of per-impact wall times \(.impact_seconds_total|floor) s -> \(.impact_seconds_total/.impacts*1000|floor/1000) s per impact"' "$WORK/out/sweep_ref/sweep_summary.json"
awk -F, 'NR==1{for(i=1;i<=NF;i++){if($i=="wall_s")w=i; if($i=="v0")v=i; if($i=="particles")p=i; if($i=="steps")st=i; if($i=="particle_steps")ps=i}}
    NR>1{n[$v]++; s[$v]+=$w; t+=$w; c++; q[$v]+=$p; z[$v]+=$st; P+=$ps}
    END{for(k in n) printf "array: v0 = %s m/s: %d impacts, %.3f core-s per impact (mean residue %.0f particles, %.0f steps per impact)\n", k, n[k], s[k]/n[k], q[k]/n[k], z[k]/n[k];
        printf "array: all: %d impacts, %.1f core-s, %.3f core-s per impact, %.3g particle-steps per core-second\n", c, t, t/c, P/t}' "$ARRAY_SWEEP/timing.csv"
say "load average at the end: $(cut -d' ' -f1-3 /proc/loadavg) (the machine is shared; the jobs ran at nice 19)"

if [ "$RESULT" = 0 ]; then say "RESULT: PASS — every merged file byte-identical to the unsharded run (wall-clock fields aside); nothing lost or duplicated after scancel + resubmit"
else say "RESULT: FAIL"; fi
exit "$RESULT"
