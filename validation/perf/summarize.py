#!/usr/bin/env python3
"""Summary of validation/perf runs (Python 3 standard library only).

  summarize.py LOGDIR SUMMARY.json TABLES.md

Reads LOGDIR/bench.jsonl and LOGDIR/stab.jsonl (bench.py), prints the tables (Markdown, also
written to TABLES.md) and writes SUMMARY.json:
* ratio_per_core: {n2000, n12000}: attrition / LAMMPS particle-steps per CPU-second,
  1 thread / 1 rank, medians of the repetitions;
* threads2_scaling: {n2000, n12000}: {attrition, lammps}: wall-clock speed-up from 1 to 2
  threads (ranks), ratio of the medians of particle-steps per wall-second;
* stable_dt: {attrition, lammps}: the largest step [s] such that it and every smaller tested
  step was stable (bench.py stab); attrition's as dt_factor x its critical-step estimate;
* plus the medians and bests of every configuration, the attrition / LAMMPS ratios per
  wall-second, and the simulated time per wall-second of each code at its stable step
  (particle-steps per wall-second / N x stable dt; attrition's stable step at each N is the
  stable factor x the critical-step estimate of that N, from the bench records).
"""
import json
import os
import statistics
import sys


def load(path):
    if not os.path.exists(path):
        return []
    return [json.loads(l) for l in open(path) if l.strip()]


def med(xs):
    return statistics.median(xs) if xs else None


def ratio(a, b):
    return a / b if a is not None and b else None


def fmt(x, spec=".3g"):
    return "–" if x is None else format(x, spec)


def stable(rec):
    if "error" in rec or rec.get("ke0") is None:
        return False
    return (rec.get("broken", 1) == 0 and rec.get("lost_atoms", 0) == 0
            and rec["ke_max"] <= 1.1 * rec["ke0"])


def largest_stable(recs, key):
    """Largest value of `key` such that it and every smaller tested value was stable."""
    best = None
    for r in sorted(recs, key=lambda r: r[key]):
        if not stable(r):
            break
        best = r
    return best


def main():
    logdir, out_json, out_md = sys.argv[1:4]
    bench = [r for r in load(os.path.join(logdir, "bench.jsonl")) if r.get("stage") == "bench"]
    stab = [r for r in load(os.path.join(logdir, "stab.jsonl")) if r.get("stage") == "stab"]
    meta_path = os.path.join(logdir, "bench_meta.json")
    meta = json.load(open(meta_path)) if os.path.exists(meta_path) else {}
    md = []
    p = md.append

    errors = [r for r in bench + stab if "error" in r]
    groups = {}
    for r in bench:
        if "error" in r:
            continue
        groups.setdefault((r["code"], r["N"], r["threads"]), []).append(r)
    ns = sorted({k[1] for k in groups}, reverse=True)
    ths = sorted({k[2] for k in groups})

    stats = {}
    for (code, n, th), rs in groups.items():
        w = [r["ps_per_wall_s"] for r in rs]
        c = [r["ps_per_cpu_s"] for r in rs]
        stats.setdefault(f"n{n}", {}).setdefault(code, {})[f"threads{th}"] = dict(
            runs=len(rs), steps=rs[0]["steps"], dt=rs[0]["dt"],
            ps_per_wall_s_median=med(w), ps_per_wall_s_best=max(w),
            ps_per_cpu_s_median=med(c), ps_per_cpu_s_best=max(c),
            wall_s_median=med([r["wall_s"] for r in rs]),
            cpu_s_median=med([r["cpu_s"] for r in rs]),
            broken_max=max(r.get("broken", 0) for r in rs),
            ke0=rs[0].get("ke0"), ke_end_median=med([r["ke_end"] for r in rs if "ke_end" in r]),
            contended_runs=sum(1 for r in rs if r.get("other_proc_max_pct", 0) > 20
                               or not r.get("gate_passed", True)),
            dt_critical=rs[0].get("dt_critical"))

    def g(n, code, th, key):
        return stats.get(f"n{n}", {}).get(code, {}).get(f"threads{th}", {}).get(key)

    # Same scene in both codes: atoms and bonds read by LAMMPS = attrition's particles and beams.
    scene = {}
    for r in bench + stab:
        if "error" in r:
            continue
        s = scene.setdefault(f"n{r['N']}", dict(attrition_beams=set(), lammps_bonds=set(),
                                               lammps_atoms=set()))
        if r["code"].startswith("attrition"):
            s["attrition_beams"].add(r["beams"])
        else:
            s["lammps_bonds"].add(r.get("bonds0"))
            s["lammps_atoms"].add(r.get("atoms0"))
    scene_ok = all(len(s["attrition_beams"] | s["lammps_bonds"]) == 1
                   and s["lammps_atoms"] <= {int(k[1:])} for k, s in scene.items())
    scene = {k: {kk: sorted(x for x in v if x is not None) for kk, v in s.items()}
             for k, s in scene.items()}
    p(f"Scene check (LAMMPS atoms = N, LAMMPS bonds = attrition beams): "
      f"{'ok' if scene_ok else 'MISMATCH'} {json.dumps(scene)}\n")

    p("## Speed (particle-steps per second; median / best of the repetitions)\n")
    p("| N | code | threads / ranks | runs | per wall-s median | per wall-s best | per CPU-s median | per CPU-s best | beams broken | final KE [J] (median) | contended runs |")
    p("|---|---|---|---|---|---|---|---|---|---|---|")
    for n in ns:
        for th in ths:
            for code in ("attrition", "attrition_mixed", "lammps"):
                s = stats.get(f"n{n}", {}).get(code, {}).get(f"threads{th}")
                if not s:
                    continue
                p(f"| {n:,} | {code} | {th} | {s['runs']} | {fmt(s['ps_per_wall_s_median'])} | "
                  f"{fmt(s['ps_per_wall_s_best'])} | {fmt(s['ps_per_cpu_s_median'])} | "
                  f"{fmt(s['ps_per_cpu_s_best'])} | {s['broken_max']} | "
                  f"{fmt(s['ke_end_median'], '.4g')} | {s['contended_runs']} |")

    ratio_per_core, ratio_wall, scaling = {}, {}, {}
    # The mixed-precision step (issue 25), when bench.py ran it (PRECISIONS=f64,mixed).
    mixed = any(k[0] == "attrition_mixed" for k in groups)
    ratio_per_core_mixed, mixed_over_f64 = {}, {}
    for n in ns:
        k = f"n{n}"
        ratio_per_core[k] = ratio(g(n, "attrition", 1, "ps_per_cpu_s_median"),
                                  g(n, "lammps", 1, "ps_per_cpu_s_median"))
        ratio_wall[k] = {f"threads{th}": ratio(g(n, "attrition", th, "ps_per_wall_s_median"),
                                               g(n, "lammps", th, "ps_per_wall_s_median"))
                         for th in ths}
        scaling[k] = {code: ratio(g(n, code, 2, "ps_per_wall_s_median"),
                                  g(n, code, 1, "ps_per_wall_s_median"))
                      for code in ("attrition", "lammps")}
        if mixed:
            scaling[k]["attrition_mixed"] = ratio(g(n, "attrition_mixed", 2, "ps_per_wall_s_median"),
                                                  g(n, "attrition_mixed", 1, "ps_per_wall_s_median"))
            ratio_per_core_mixed[k] = ratio(g(n, "attrition_mixed", 1, "ps_per_cpu_s_median"),
                                            g(n, "lammps", 1, "ps_per_cpu_s_median"))
            mixed_over_f64[k] = dict(
                threads1_per_cpu_s=ratio(g(n, "attrition_mixed", 1, "ps_per_cpu_s_median"),
                                         g(n, "attrition", 1, "ps_per_cpu_s_median")),
                **{f"threads{th}_per_wall_s": ratio(g(n, "attrition_mixed", th, "ps_per_wall_s_median"),
                                                    g(n, "attrition", th, "ps_per_wall_s_median"))
                   for th in ths})
    p("\n## attrition / LAMMPS (medians)\n")
    p("| N | per CPU-s, 1 thread (`ratio_per_core`) | " +
      " | ".join(f"per wall-s, {th} thread(s)" for th in ths) + " |")
    p("|---|---|" + "---|" * len(ths))
    for n in ns:
        k = f"n{n}"
        p(f"| {n:,} | {fmt(ratio_per_core[k])} | " +
          " | ".join(fmt(ratio_wall[k][f'threads{th}']) for th in ths) + " |")
    p("\n## Wall-clock speed-up from 1 to 2 threads / ranks (`threads2_scaling`, medians)\n")
    p("| N | attrition | LAMMPS |")
    p("|---|---|---|")
    for n in ns:
        k = f"n{n}"
        p(f"| {n:,} | {fmt(scaling[k]['attrition'])} | {fmt(scaling[k]['lammps'])} |")
    if mixed:
        p("\n## The mixed-precision step (`[time] precision = \"mixed\"`, medians)\n")
        p("| N | mixed / LAMMPS per CPU-s, 1 thread (`ratio_per_core_mixed`) | mixed / f64, 1 thread per CPU-s | " +
          " | ".join(f"mixed / f64 per wall-s, {th} thread(s)" for th in ths) +
          " | mixed 1 → 2 threads |")
        p("|---|---|---|" + "---|" * len(ths) + "---|")
        for n in ns:
            k = f"n{n}"
            m = mixed_over_f64[k]
            p(f"| {n:,} | {fmt(ratio_per_core_mixed[k])} | {fmt(m['threads1_per_cpu_s'])} | " +
              " | ".join(fmt(m[f'threads{th}_per_wall_s']) for th in ths) +
              f" | {fmt(scaling[k]['attrition_mixed'])} |")

    # Stability
    sa = [r for r in stab if r["code"] == "attrition" and "error" not in r]
    sl = [r for r in stab if r["code"] == "lammps" and "error" not in r]
    ba = largest_stable(sa, "dt_factor") if sa else None
    bl = largest_stable(sl, "dt") if sl else None
    stable_dt = dict(attrition=ba["dt"] if ba else None, lammps=bl["dt"] if bl else None)
    # The largest tested step was stable: the limit is only a lower bound.
    lower_bound = dict(attrition=bool(sa) and all(stable(r) for r in sa),
                       lammps=bool(sl) and all(stable(r) for r in sl))
    p("\n## Largest stable step (resting sample at {} m/s toward the wall, {} steps)\n".format(
        (sa or sl or [{}])[0].get("v0"), (sa or sl or [{}])[0].get("steps")))
    p("| code | N | step [s] | step / attrition dt_crit | stable | broken | max KE / KE0 | atoms lost |")
    p("|---|---|---|---|---|---|---|---|")
    crit_stab = sa[0]["dt_critical"] if sa else None
    for r in sorted(sa, key=lambda r: r["dt"]) + sorted(sl, key=lambda r: r["dt"]):
        p(f"| {r['code']} | {r['N']:,} | {fmt(r['dt'], '.4g')} | {fmt(ratio(r['dt'], crit_stab), '.3f')} | "
          f"{'yes' if stable(r) else 'no'} | {r.get('broken')} | {fmt(ratio(r['ke_max'], r['ke0']), '.3f')} | "
          f"{r.get('lost_atoms', 0)} |")
    p(f"\nstable_dt: attrition {fmt(stable_dt['attrition'], '.4g')} s "
      f"({fmt(ba['dt_factor'] if ba else None)} x its estimate {fmt(crit_stab, '.4g')} s), "
      f"LAMMPS {fmt(stable_dt['lammps'], '.4g')} s; ratio {fmt(ratio(stable_dt['attrition'], stable_dt['lammps']))}")
    for code, lb in lower_bound.items():
        if lb:
            p(f"\n**{code}: every tested step was stable; its stable_dt is only a lower bound.**")

    # Simulated time per wall-second at each code's stable step.
    sim = {}
    for n in ns:
        k = f"n{n}"
        for th in ths:
            crit_n = g(n, "attrition", th, "dt_critical")
            dta = ba["dt_factor"] * crit_n if ba and crit_n else None
            dtl = stable_dt["lammps"]
            wa = g(n, "attrition", th, "ps_per_wall_s_median")
            wl = g(n, "lammps", th, "ps_per_wall_s_median")
            a = wa / n * dta if wa and dta else None
            b = wl / n * dtl if wl and dtl else None
            sim.setdefault(k, {})[f"threads{th}"] = dict(
                attrition=a, lammps=b, ratio=ratio(a, b), attrition_dt=dta, lammps_dt=dtl)
    p("\n## Simulated time per wall-second at each code's stable step (medians)\n")
    p("| N | threads / ranks | attrition [s/s] (dt) | LAMMPS [s/s] (dt) | ratio |")
    p("|---|---|---|---|---|")
    for n in ns:
        for th in ths:
            s = sim[f"n{n}"][f"threads{th}"]
            p(f"| {n:,} | {th} | {fmt(s['attrition'])} ({fmt(s['attrition_dt'], '.3g')}) | "
              f"{fmt(s['lammps'])} ({fmt(s['lammps_dt'], '.3g')}) | {fmt(s['ratio'])} |")
    if errors:
        p(f"\n**{len(errors)} failed runs** (see the logs): " +
          "; ".join(f"{r.get('code')} N={r.get('N')} {str(r.get('error'))[:80]!r}" for r in errors[:5]))

    summary = dict(
        ratio_per_core=ratio_per_core,
        threads2_scaling=scaling,
        **(dict(ratio_per_core_mixed=ratio_per_core_mixed, mixed_over_f64=mixed_over_f64)
           if mixed else {}),
        stable_dt=stable_dt,
        stable_dt_detail=dict(
            attrition=dict(dt_factor=ba["dt_factor"] if ba else None, dt_critical=crit_stab,
                           N=sa[0]["N"] if sa else None,
                           tested=[[r["dt_factor"], r["dt"], stable(r)] for r in sorted(sa, key=lambda r: r["dt"])]),
            lammps=dict(N=sl[0]["N"] if sl else None,
                        tested=[[r["dt"], stable(r)] for r in sorted(sl, key=lambda r: r["dt"])]),
            lower_bound=lower_bound,
            test="no beam/bond broken, no atom lost, max KE <= 1.1 x initial"),
        ratio_per_wall=ratio_wall,
        sim_time_per_wall_s=sim,
        speeds=stats,
        scene_check=dict(ok=scene_ok, **scene),
        failed_runs=len(errors),
        meta=meta,
    )
    text = "\n".join(md) + "\n"
    print(text)
    with open(out_md, "w") as f:
        f.write("<!-- written by validation/perf/summarize.py; do not edit -->\n\n" + text)
    with open(out_json, "w") as f:
        json.dump(summary, f, indent=1, sort_keys=False)
        f.write("\n")
    print(f"wrote {out_json} and {out_md}")


if __name__ == "__main__":
    main()
