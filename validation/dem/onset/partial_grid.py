#!/usr/bin/env python3
"""Preliminary onset readings from an unfinished `dem phases` grid (its task files only): per
orientation, the grid bracket of the first broken beam and the speed of a mass-loss level
(interpolated in (ln v0, 1 - m_1st) between grid speeds, as `dem onset` does), their means
and standard errors. No bisection and no v_f: a check, not the onset summary.

    validation/dem/onset/partial_grid.py PHASES_DIR [LEVEL ...]   (levels default 0.001 0.003 0.01)
"""
import glob, json, math, os, statistics, sys
from collections import defaultdict

d = sys.argv[1]
levels = [float(x) for x in sys.argv[2:]] or [0.001, 0.003, 0.01]
grid = defaultdict(dict)
for f in glob.glob(os.path.join(d, "tasks", "v0_*.json")):
    j = json.load(open(f))
    grid[j["sample"]][j["v0"]] = (j["broken_beams"], 1.0 - j["m_1st"])


def mean_err(x):
    return statistics.mean(x), (statistics.stdev(x) / math.sqrt(len(x)) if len(x) > 1 else float("nan"))


first, at = [], defaultdict(list)
for s, g in sorted(grid.items()):
    v = sorted(g)
    k = next((i for i, x in enumerate(v) if g[x][0] > 0), None)
    if k is not None and k > 0:
        first.append(math.sqrt(v[k - 1] * v[k]))
    for lv in levels:
        for a, b in zip(v, v[1:]):
            la, lb = g[a][1], g[b][1]
            if la < lv <= lb:
                t = (lv - la) / (lb - la)
                at[lv].append(math.exp(math.log(a) + t * math.log(b / a)))
                break
print(f"{len(grid)} orientations, {sum(len(g) for g in grid.values())} grid impacts")
m, e = mean_err(first)
print(f"first broken beam (geometric mean of its grid bracket): {m:.2f} +- {e:.2f} m/s ({len(first)} orientations)")
for lv in levels:
    m, e = mean_err(at[lv])
    print(f"loss {100 * lv:g} %: {m:.2f} +- {e:.2f} m/s ({len(at[lv])} orientations)")
