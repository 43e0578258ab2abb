#!/usr/bin/env python3
"""v_f of an unfinished `dem phases` grid from its task files: the refined maximum of
<m_2nd>(v0) (the vertex of the parabola in ln v0 through the largest mean and its two
neighbours, as attrition::analysis::phase_diagram::peak_location), with a bootstrap over the
orientations of each speed (Python's random, seed 1: not the CLI's ChaCha8 stream). A check of
a grid the CLI cannot summarise yet, not the phases summary.

    validation/dem/onset/partial_vf.py PHASES_DIR[,PHASES_DIR2,…] [RESAMPLES]

Several directories (comma-separated) pool their task files: grids of the same body, model
and seed that extend one another (e.g. n12000_paper/vf05 and its lower extension vf05lo).
"""
import glob, json, math, os, random, statistics, sys
from collections import defaultdict

d = sys.argv[1]
resamples = int(sys.argv[2]) if len(sys.argv) > 2 else 200
g = defaultdict(list)
for f in (f for dd in d.split(",") for f in glob.glob(os.path.join(dd, "tasks", "v0_*.json"))):
    j = json.load(open(f))
    g[j["v0"]].append(j["m_2nd"])
x = sorted(g)


def peak(y):
    k = max(range(len(y)), key=lambda i: y[i])
    if k == 0 or k + 1 == len(x):
        return x[k]
    u0, u1, u2 = (math.log(x[k - 1]), math.log(x[k]), math.log(x[k + 1]))
    y0, y1, y2 = y[k - 1], y[k], y[k + 1]
    d01 = (y1 - y0) / (u1 - u0)
    d12 = (y2 - y1) / (u2 - u1)
    curv = (d12 - d01) / (u2 - u0)
    if curv >= 0:
        return x[k]
    u = 0.5 * (u0 + u1) - d01 / (2 * curv)
    return math.exp(min(max(u, u0), u2))


value = peak([statistics.mean(g[v]) for v in x])
rng = random.Random(1)
boot = [peak([statistics.mean(rng.choice(g[v]) for _ in g[v]) for v in x]) for _ in range(resamples)]
print(f"{sum(len(g[v]) for v in x)} grid impacts at {[round(v, 2) for v in x]} m/s, orientations per speed {[len(g[v]) for v in x]}")
print("<m_2nd> per speed: " + ", ".join(f"{statistics.mean(g[v]):.3f}" for v in x))
print(f"v_f = {value:.2f} +- {statistics.stdev(boot):.2f} m/s")
