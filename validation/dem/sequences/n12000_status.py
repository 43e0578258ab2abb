#!/usr/bin/env python3
"""Status of an unfinished `dem sweep` from its task files and checkpoints: per sequence the
impacts made, m_r at 100/200/300/400 and the relative loss between impacts 300 and 400.

    validation/dem/sequences/n12000_status.py RUN_DIR
"""
import glob, json, os, sys

d = sys.argv[1]
for f in sorted(glob.glob(os.path.join(d, "tasks", "v0_*"))):
    name = os.path.basename(f)
    if name.endswith(".checkpoint") and os.path.exists(f[: -len(".checkpoint")] + ".json"):
        continue
    j = json.load(open(f))
    m = {r["impact"]: r["m_r"] for r in j["rows"]}
    last = max(m)
    at = " ".join(f"{m[k]:.4f}" if k in m else "  -   " for k in (100, 200, 300, 400))
    loss = f"{100 * (1 - m[400] / m[300]):.2f} %" if 400 in m and 300 in m else "-"
    state = "finished" if name.endswith(".json") else "checkpoint"
    key = name.rsplit(".", 1)[0]
    print(f"{key:24s} {state:10s} impacts {last:3d}  m_r(100..400) {at}  loss 300->400 {loss}")
