#!/usr/bin/env python3
"""Timing and stability runs of attrition and LAMMPS BPM on the same scene (validation/perf).

Called by validation/perf/run.sh (which builds, installs, packs and exports first); Python 3
standard library only. Every run is one JSON line in OUT/bench.jsonl or OUT/stab.jsonl (the
file is rewritten by each stage); LAMMPS logs go to OUT/lammps/.

  bench.py bench --out DIR [--ns 12000,2000] [--threads 1,2] [--reps 3] [--steps 4000]
                 [--dt 2.5e-8] [--v0 20]
  bench.py stab  --out DIR [--n 2000] [--steps 4000] [--v0 0.5]
                 [--attr-factors 0.9,0.95,1.0,1.02,1.05] [--lammps-dts 2.5e-8,3e-8,...]

Bench order (per N, per repetition): attrition 1 thread, LAMMPS 1 rank, attrition 2 threads,
LAMMPS 2 ranks (A1 L1 A2 L2), so that a slow spell of the machine hits both codes.

Load gate: before each run, wait until no other process uses more than --gate-pct (20) % of a
core over a 1-s sample (any nice value); after --gate-max-wait seconds run anyway and record
gate_passed = false. During each run a monitor samples the other processes every 2 s and
records the largest total and single CPU share (other_cpu_max_pct, other_proc_max_pct), so a
contended run can be spotted (and dropped) afterwards.

Stable step: no beam/bond broken, no atom lost, max kinetic energy (translational +
rotational, sampled every 100 steps in both codes) <= 1.1 x the initial one, over STEPS steps
of the resting sample moving at V0 toward the wall (5 um away).
"""
import argparse
import json
import os
import re
import resource
import subprocess
import sys
import threading
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
TICK = os.sysconf("SC_CLK_TCK")


def env_or(name, default):
    v = os.environ.get(name)
    return v if v else default


TARGET = env_or("CARGO_TARGET_DIR", os.path.join(ROOT, "target"))
PERF_BIN = env_or("PERF_BIN", os.path.join(TARGET, "release", "examples", "perf_fixed"))
VENV = env_or("PERF_VENV", os.path.join(ROOT, "out", "perf", "venv"))
WORK = env_or("PERF_WORK", os.path.join(ROOT, "out", "perf"))
LMP = os.path.join(VENV, "bin", "lmp")
MPIRUN = os.path.join(VENV, "bin", "mpirun")
LMP_IN = os.path.join(HERE, "in.fixed.lmp")
NICE = os.environ.get("NICE", "nice -n 19").split()
PRESET = env_or("PRESET", "paper")
# Arithmetic of attrition's beam law (issue 25): "f64", or "f64,mixed" to interleave a third
# run per repetition with [time] precision = "mixed" (recorded as code "attrition_mixed").
PRECISIONS = [x for x in env_or("PRECISIONS", "f64").split(",") if x]


# ---------------------------------------------------------------- process accounting


def proc_times():
    """{pid: (ppid, utime + stime in ticks, comm)} of every process."""
    out = {}
    for d in os.listdir("/proc"):
        if not d.isdigit():
            continue
        try:
            with open(f"/proc/{d}/stat") as f:
                s = f.read()
        except OSError:
            continue
        r = s.rfind(")")
        comm = s[s.find("(") + 1 : r]
        f = s[r + 2 :].split()
        out[int(d)] = (int(f[1]), int(f[11]) + int(f[12]), comm)
    return out


def ours(snap):
    """This process and all its descendants."""
    me = {os.getpid()}
    grew = True
    while grew:
        grew = False
        for pid, (ppid, _, _) in snap.items():
            if ppid in me and pid not in me:
                me.add(pid)
                grew = True
    return me


def other_cpu(interval):
    """(total %, largest single %, its name) of the processes not ours over `interval` s."""
    a = proc_times()
    time.sleep(interval)
    b = proc_times()
    mine = ours(b) | ours(a)
    tot, top, name = 0.0, 0.0, ""
    for pid, (_, t1, comm) in b.items():
        if pid in mine or pid not in a:
            continue
        pct = 100.0 * (t1 - a[pid][1]) / TICK / interval
        tot += pct
        if pct > top:
            top, name = pct, f"{comm}[{pid}]"
    return tot, top, name


def gate(args):
    t0 = time.time()
    while True:
        tot, top, name = other_cpu(1.0)
        if top <= args.gate_pct:
            return dict(gate_wait_s=round(time.time() - t0, 1), gate_passed=True)
        if time.time() - t0 > args.gate_max_wait:
            print(f"  load gate: giving up after {args.gate_max_wait} s ({name} at {top:.0f} %)",
                  flush=True)
            return dict(gate_wait_s=round(time.time() - t0, 1), gate_passed=False,
                        gate_busy=name, gate_busy_pct=round(top, 1))
        print(f"  load gate: {name} uses {top:.0f} % of a core; waiting {args.gate_poll} s",
              flush=True)
        time.sleep(args.gate_poll)


class Monitor:
    """Samples the other processes every 2 s while a run goes on."""

    def __init__(self):
        self.tot = 0.0
        self.top = 0.0
        self.name = ""
        self.stop = threading.Event()
        self.th = threading.Thread(target=self.loop, daemon=True)

    def loop(self):
        while not self.stop.is_set():
            tot, top, name = other_cpu(2.0)
            self.tot = max(self.tot, tot)
            if top > self.top:
                self.top, self.name = top, name

    def __enter__(self):
        self.th.start()
        return self

    def __exit__(self, *exc):
        self.stop.set()
        self.th.join()

    def record(self):
        return dict(other_cpu_max_pct=round(self.tot, 1), other_proc_max_pct=round(self.top, 1),
                    other_proc_max=self.name)


def timed(cmd, env):
    """Runs cmd; returns (stdout, stderr, returncode, whole-command wall s, children CPU s)."""
    r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    p = subprocess.run(cmd, env=env, capture_output=True, text=True)
    wall = time.perf_counter() - t0
    r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (r1.ru_utime - r0.ru_utime) + (r1.ru_stime - r0.ru_stime)
    return p.stdout, p.stderr, p.returncode, wall, cpu


# ---------------------------------------------------------------- the two codes


def sample_dir(n):
    return os.path.join(WORK, f"n{n}")


def run_attrition(n, threads, steps, dt, v0, ke_every=0, precision="f64"):
    sample = os.path.join(sample_dir(n), "sample.json")
    cmd = NICE + [PERF_BIN, "run", sample, str(steps), str(dt), str(v0), str(threads),
                  "--ke-every", str(ke_every), "--preset", PRESET]
    if precision != "f64":
        path = os.path.join(WORK, f"precision_{precision}.toml")
        with open(path, "w") as f:
            f.write(f'[time]\nprecision = "{precision}"\n')
        cmd += ["--params", path]
    env = dict(os.environ, RAYON_NUM_THREADS=str(threads))
    out, err, rc, wall, cpu = timed(cmd, env)
    lines = [l for l in out.splitlines() if l.startswith("{")]
    if rc != 0 or not lines:
        return dict(code="attrition", N=n, threads=threads, error=(err or out)[-2000:], rc=rc)
    rec = json.loads(lines[-1])
    rec.update(command_wall_s=round(wall, 4), tree_cpu_s=round(cpu, 3), precision=precision)
    if precision != "f64":
        rec["code"] = f"attrition_{precision}"
    return rec


LOOP_RE = re.compile(r"Loop time of ([0-9.eE+-]+) on (\d+) procs for (\d+) steps with (\d+) atoms")
CPU_RE = re.compile(r"([0-9.]+)% CPU use with (\d+) MPI tasks x (\d+) OpenMP threads")
SECTION_RE = re.compile(r"^(Pair|Bond|Neigh|Comm|Output|Modify|Other)\s*\|.*\|\s*([0-9.]+)\s*$", re.M)


def parse_lammps_log(path):
    text = open(path).read()
    d = {}
    m = re.search(r"^LAMMPS \((.*)\)", text, re.M)
    d["lammps_version"] = m.group(1) if m else None
    m = re.search(r"^\s*(\d+) atoms\s*$", text, re.M)
    d["atoms0"] = int(m.group(1)) if m else None
    m = re.search(r"^\s*(\d+) bonds\s*$", text, re.M)
    d["bonds0"] = int(m.group(1)) if m else None
    d["bond_types"] = len(re.findall(r"^bond_coeff ", text, re.M))
    m = LOOP_RE.search(text)
    if m:
        d.update(loop_s=float(m.group(1)), ranks=int(m.group(2)), steps_done=int(m.group(3)),
                 atoms_end=int(m.group(4)))
    m = CPU_RE.search(text)
    if m:
        d.update(cpu_use_pct=float(m.group(1)), omp_threads=int(m.group(3)))
    d["sections_pct"] = {k: float(v) for k, v in SECTION_RE.findall(text)}
    m = re.search(r"Neighbor list builds = (\d+)", text)
    d["rebuilds"] = int(m.group(1)) if m else None
    # thermo table: header "Step Time KinEng c_ker v_ketot v_nbonds c_zmin Atoms CPU"
    rows, cols, inside = [], None, False
    for line in text.splitlines():
        f = line.split()
        if f[:1] == ["Step"]:
            cols, inside = f, True
            continue
        if inside:
            if line.startswith("Loop time"):
                inside = False
                continue
            try:
                rows.append([float(x) for x in f])
            except ValueError:
                pass
    if cols and rows:
        ci = {c: i for i, c in enumerate(cols)}
        ke = [r[ci["v_ketot"]] for r in rows]
        d.update(ke0=ke[0], ke_end=ke[-1], ke_max=max(ke), bonds_end=rows[-1][ci["v_nbonds"]],
                 zmin_centre=rows[-1][ci["c_zmin"]], atoms_thermo_end=int(rows[-1][ci["Atoms"]]),
                 thermo_rows=len(rows))
    return d


def run_lammps(n, ranks, steps, dt, v0, thermo, logdir, tag):
    sd = sample_dir(n)
    os.makedirs(logdir, exist_ok=True)
    log = os.path.join(logdir, f"{tag}.log")
    cmd = NICE + [MPIRUN, "-np", str(ranks), LMP, "-in", LMP_IN,
                  "-var", "DATA", os.path.join(sd, f"n{n}.lmpdata"),
                  "-var", "COEFFS", os.path.join(sd, "coeffs.lmp"),
                  "-var", "V0", str(v0), "-var", "DT", str(dt), "-var", "STEPS", str(steps),
                  "-var", "THERMO", str(thermo), "-log", log, "-screen", "none"]
    env = dict(os.environ, OMP_NUM_THREADS="1")
    env["PATH"] = os.path.join(VENV, "bin") + os.pathsep + env.get("PATH", "")
    out, err, rc, wall, cpu = timed(cmd, env)
    rec = dict(code="lammps", N=n, threads=ranks, steps=steps, dt=dt, v0=v0, log=os.path.relpath(log, ROOT))
    if not os.path.exists(log):
        rec.update(error=(err or out)[-2000:], rc=rc)
        return rec
    d = parse_lammps_log(log)
    rec.update(d)
    if rc != 0 or "loop_s" not in d:
        rec.update(error=(err or out or open(log).read())[-2000:], rc=rc)
        return rec
    ps = n * steps
    cpu_s = d["loop_s"] * d["ranks"] * d.get("cpu_use_pct", 100.0) / 100.0
    rec.update(particle_steps=ps, wall_s=d["loop_s"], cpu_s=cpu_s, ps_per_wall_s=ps / d["loop_s"],
               ps_per_cpu_s=ps / cpu_s, broken=int(round(d["bonds0"] - d["bonds_end"])),
               lost_atoms=d["atoms0"] - d["atoms_end"], beams=d["bonds0"],
               command_wall_s=round(wall, 4), tree_cpu_s=round(cpu, 3))
    return rec


# ---------------------------------------------------------------- stages


def emit(fh, rec, extra):
    rec = dict(extra, **rec)
    rec["utc"] = time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime())
    fh.write(json.dumps(rec, sort_keys=True) + "\n")
    fh.flush()
    short = {k: rec.get(k) for k in ("code", "N", "threads", "steps", "dt", "wall_s", "cpu_s",
                                     "ps_per_wall_s", "ps_per_cpu_s", "broken", "ke_end",
                                     "other_cpu_max_pct", "error")}
    print("  " + json.dumps({k: v for k, v in short.items() if v is not None}), flush=True)
    return rec


def one(fh, args, kind, n, threads, steps, dt, v0, extra, ke_every=0, thermo=1000, tag=""):
    g = gate(args)
    with Monitor() as mon:
        if kind.startswith("attrition"):
            prec = kind[len("attrition_"):] if kind != "attrition" else "f64"
            rec = run_attrition(n, threads, steps, dt, v0, ke_every, prec)
        else:
            rec = run_lammps(n, threads, steps, dt, v0, thermo, os.path.join(args.out, "lammps"), tag)
    rec.update(g)
    rec.update(mon.record())
    return emit(fh, rec, extra)


def meta(args):
    def sh(cmd):
        try:
            return subprocess.run(cmd, capture_output=True, text=True, cwd=ROOT).stdout.strip()
        except OSError:
            return None
    cpu = None
    try:
        for line in open("/proc/cpuinfo"):
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    return dict(utc=time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()), cpus=os.cpu_count(),
                cpu_model=cpu, kernel=os.uname().release,
                attrition_commit=sh(["git", "rev-parse", "HEAD"]),
                attrition_dirty=bool(sh(["git", "status", "--porcelain", "--untracked-files=no"])),
                nice=" ".join(NICE), preset=PRESET, precisions=PRECISIONS, argv=sys.argv[1:],
                lammps_pip=sh([os.path.join(VENV, "bin", "pip"), "list", "--format=freeze"]))


def bench(args):
    os.makedirs(args.out, exist_ok=True)
    json.dump(meta(args), open(os.path.join(args.out, "bench_meta.json"), "w"), indent=1)
    with open(os.path.join(args.out, "bench.jsonl"), "w") as fh:
        for n in args.ns:
            for rep in range(1, args.reps + 1):
                for th in args.threads:
                    kinds = ["attrition"] + [f"attrition_{x}" for x in PRECISIONS if x != "f64"]
                    for kind in kinds + ["lammps"]:
                        print(f"bench N={n} rep {rep}/{args.reps} {kind} {th} thread(s)/rank(s)",
                              flush=True)
                        one(fh, args, kind, n, th, args.steps, args.dt, args.v0,
                            dict(stage="bench", rep=rep), tag=f"bench_n{n}_np{th}_rep{rep}")


def stable(rec):
    if "error" in rec or rec.get("ke0") is None:
        return False
    return (rec.get("broken", 1) == 0 and rec.get("lost_atoms", 0) == 0
            and rec["ke_max"] <= 1.1 * rec["ke0"])


def scan(values, test, refine):
    """Tests ascending `values`, stops after two failures in a row; then bisects `refine`
    times between the largest stable value and the next (failed) one. Returns the tested
    (value, stable) pairs."""
    done, fails = [], 0
    for v in values:
        ok = test(v)
        done.append((v, ok))
        fails = 0 if ok else fails + 1
        if fails >= 2:
            break
    for _ in range(refine):
        good = [v for v, ok in sorted(done) if ok]
        bad = [v for v, ok in sorted(done) if not ok and (not good or v > good[-1])]
        if not good or not bad:
            break
        mid = float(f"{0.5 * (good[-1] + bad[0]):.4g}")
        if mid in (v for v, _ in done):
            break
        done.append((mid, test(mid)))
    return done


def stab(args):
    os.makedirs(args.out, exist_ok=True)
    with open(os.path.join(args.out, "stab.jsonl"), "w") as fh:
        n = args.n

        def attr(f):
            print(f"stab attrition N={n} dt = {f} x dt_crit", flush=True)
            r = one(fh, args, "attrition", n, 1, args.steps, f"{f}*crit", args.v0,
                    dict(stage="stab", dt_factor=f), ke_every=100)
            return stable(r)

        def lmp(dt):
            print(f"stab LAMMPS N={n} dt = {dt:g} s", flush=True)
            r = one(fh, args, "lammps", n, 1, args.steps, dt, args.v0, dict(stage="stab"),
                    thermo=100, tag=f"stab_n{n}_dt{dt:g}")
            return stable(r)

        a = scan(args.attr_factors, attr, 0)
        if a and not a[0][1]:  # the first factor failed: look lower
            scan([0.8, 0.5], attr, 0)
        scan(args.lammps_dts, lmp, args.refine)


def floats(s):
    return [float(x) for x in s.split(",") if x]


def ints(s):
    return [int(x) for x in s.split(",") if x]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("stage", choices=["bench", "stab"])
    ap.add_argument("--out", required=True)
    ap.add_argument("--ns", type=ints, default=[12000, 2000])
    ap.add_argument("--threads", type=ints, default=[1, 2])
    ap.add_argument("--reps", type=int, default=3)
    ap.add_argument("--steps", type=int, default=4000)
    ap.add_argument("--dt", type=float, default=2.5e-8)
    ap.add_argument("--v0", type=float, default=None)
    ap.add_argument("--n", type=int, default=2000)
    ap.add_argument("--attr-factors", type=floats, default=[0.9, 0.95, 1.0, 1.02, 1.05])
    ap.add_argument("--lammps-dts", type=floats,
                    default=[2.5e-8, 3e-8, 3.5e-8, 4e-8, 5e-8, 6e-8, 8e-8, 1e-7, 1.2e-7, 1.5e-7,
                             2e-7, 2.5e-7, 3e-7])
    ap.add_argument("--refine", type=int, default=2,
                    help="bisections of the LAMMPS limit after the coarse scan")
    ap.add_argument("--gate-pct", type=float, default=20.0)
    ap.add_argument("--gate-poll", type=float, default=15.0)
    ap.add_argument("--gate-max-wait", type=float, default=1800.0)
    args = ap.parse_args()
    if args.v0 is None:
        args.v0 = 20.0 if args.stage == "bench" else 0.5
    for p in (PERF_BIN, LMP, MPIRUN):
        if not os.path.exists(p):
            sys.exit(f"bench.py: {p} missing (run validation/perf/run.sh install samples first)")
    (bench if args.stage == "bench" else stab)(args)


if __name__ == "__main__":
    main()
