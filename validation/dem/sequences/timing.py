#!/usr/bin/env python3
"""Cost of the impacts of a `dem sweep` (validation/dem/sequences/RESULTS.md, speed section).

Reads DIR/timing.csv and DIR/sequences.csv and prints, per speed: impacts, mean residue size,
mean steps and wall time per impact, particle-steps per second, and the least-squares split
    wall = c0 + c1 * particle_steps
of every impact into a fixed part c0 (set-up of the world, fragments, the residue cut and its
descriptors) and a part proportional to the simulated particle-steps (the time stepping).
Usage: validation/dem/sequences/timing.py DIR
"""
import csv
import sys
from collections import defaultdict

d = sys.argv[1]
rows = list(csv.DictReader(open(f"{d}/timing.csv")))
by = defaultdict(list)
for r in rows:
    by[float(r["v0"])].append(r)


def fit(rs):
    x = [float(r["particle_steps"]) for r in rs]
    y = [float(r["wall_s"]) for r in rs]
    n = len(x)
    mx, my = sum(x) / n, sum(y) / n
    sxx = sum((a - mx) ** 2 for a in x)
    sxy = sum((a - mx) * (b - my) for a, b in zip(x, y))
    c1 = sxy / sxx if sxx > 0 else 0.0
    return my - c1 * mx, c1


print("v0 [m/s] | impacts | mean particles | mean steps | wall/impact [s] | particle-steps/s | c0 [s] | stepping share")
print("---|---|---|---|---|---|---|---")
for v0 in sorted(by):
    rs = by[v0]
    n = len(rs)
    parts = sum(float(r["particles"]) for r in rs) / n
    steps = sum(float(r["steps"]) for r in rs) / n
    wall = sum(float(r["wall_s"]) for r in rs)
    ps = sum(float(r["particle_steps"]) for r in rs)
    c0, c1 = fit(rs)
    share = c1 * ps / wall if wall > 0 else 0.0
    print(f"{v0:.2f} | {n} | {parts:.0f} | {steps:.0f} | {wall / n:.3f} | {ps / wall:.3g} | {c0:.4f} | {share:.2f}")
allr = rows
c0, c1 = fit(allr)
wall = sum(float(r["wall_s"]) for r in allr)
ps = sum(float(r["particle_steps"]) for r in allr)
print(f"all | {len(allr)} | | | {wall / len(allr):.3f} | {ps / wall:.3g} | {c0:.4f} | {c1 * ps / wall:.2f}")
