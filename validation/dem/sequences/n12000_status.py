#!/usr/bin/env python3
"""Status of an unfinished `dem sweep` from its task files and checkpoints: per sequence the
impacts made, m_r at 100/200/400/600/800, the relative loss over its last hundred impacts, and
c/a, b/a, S/S0 at its last impact (a checkpoint's rows are those made so far).

    validation/dem/sequences/n12000_status.py RUN_DIR
"""
import glob, json, os, sys

d = sys.argv[1]
print(f"{'task':24s} {'state':10s} {'impacts':>7s}  m_r at 100 200 400 600 800"
      f"              late loss   c/a    b/a    S/S0")
for f in sorted(glob.glob(os.path.join(d, "tasks", "v0_*"))):
    name = os.path.basename(f)
    if name.endswith(".checkpoint") and os.path.exists(f[: -len(".checkpoint")] + ".json"):
        continue
    j = json.load(open(f))
    rows = {r["impact"]: r for r in j["rows"]}
    last = max(rows)
    at = " ".join(f"{rows[k]['m_r']:.4f}" if k in rows else "  -   " for k in (100, 200, 400, 600, 800))
    loss = (f"{100 * (1 - rows[last]['m_r'] / rows[last - 100]['m_r']):5.2f} %"
            if last - 100 in rows else "   -   ")
    r = rows[last]
    state = "finished" if name.endswith(".json") else "checkpoint"
    key = name.rsplit(".", 1)[0]
    print(f"{key:24s} {state:10s} {last:7d}  {at}  {loss}  {r['c_over_a']:.3f}  {r['b_over_a']:.3f}"
          f"  {r['S_over_S0']:.3f}")
