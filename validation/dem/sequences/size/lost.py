#!/usr/bin/env python3
"""Which particles a residue lost (issue 32 item 5), from `dem sequence --vtk` output.

The residue files DIR/vtk/residue_NNNN.vtk hold the residue after impact NNNN in the body's
reference configuration, i.e. at the sample's own coordinates, so a particle is lost at the
first impact whose residue no longer holds its position. Every particle of the sample is
classed by where it sits in the packed cuboid and by its bonds:

  site      corner (within 1.5 <d> of three faces of the box), edge (two), face (one), interior;
  outer     the sample's outer-layer flag (dem pack);
  beams     its beams in the intact sample (coordination of the beam network).

Prints, per class, how many particles the sample has and what fraction the sequence lost by
impacts 10, 50, 100, 200 and the last; writes OUT.csv with one row per lost particle (index,
impact at which it left, site, outer, beams, depth below the nearest face in <d>).

    lost.py SAMPLE.json SEQUENCE_DIR OUT.csv
"""
import csv, glob, json, os, sys
from collections import Counter


def points(path):
    with open(path) as f:
        lines = f.read().split("\n")
    i = next(k for k, l in enumerate(lines) if l.startswith("POINTS"))
    n = int(lines[i].split()[1])
    return {tuple(map(float, lines[i + 1 + k].split())) for k in range(n)}


def main():
    sample, d, out = sys.argv[1:4]
    s = json.load(open(sample))
    pos, rad, side = s["positions"], s["radii"], s["box_sides"]
    n = len(pos)
    dmean = 2 * sum(rad) / n
    beams = Counter()
    for b in s["beams"]:
        i, j = (b[0], b[1]) if isinstance(b, list) else (b["i"], b["j"])
        beams[i] += 1
        beams[j] += 1
    # the VTK writer prints the shortest round-trip form ({:e}), so the floats match exactly
    key = [tuple(p) for p in pos]
    site, depth = [], []
    for p in pos:
        dist = [min(p[a], side[a] - p[a]) for a in range(3)]
        near = sum(x < 1.5 * dmean for x in dist)
        site.append(["interior", "face", "edge", "corner"][near])
        depth.append(min(dist) / dmean)
    files = sorted(glob.glob(os.path.join(d, "vtk", "residue_[0-9]*.vtk")))
    left = [None] * n
    alive = set(range(n))
    for f in files:
        k = int(os.path.basename(f)[8:12])
        have = points(f)
        for i in list(alive):
            if key[i] not in have:
                left[i] = k
                alive.discard(i)
    last = int(os.path.basename(files[-1])[8:12])
    marks = [m for m in (10, 50, 100, 200) if m < last] + [last]
    classes = {"all": lambda i: True}
    for c in ("corner", "edge", "face", "interior"):
        classes[c] = lambda i, c=c: site[i] == c
    classes["outer layer"] = lambda i: s["outer"][i]
    classes["not outer"] = lambda i: not s["outer"][i]
    for lo, hi in ((0, 9), (10, 12), (13, 15), (16, 99)):
        classes[f"{lo}-{hi} beams" if hi < 99 else f">= {lo} beams"] = (
            lambda i, lo=lo, hi=hi: lo <= beams[i] <= hi)
    print(f"{n} particles, <d> = {dmean:.3e} m, residue files up to impact {last}")
    print("class".ljust(14) + "count".rjust(7) + "".join(f"{'lost@' + str(m):>10}" for m in marks))
    for name, f in classes.items():
        idx = [i for i in range(n) if f(i)]
        if not idx:
            continue
        frac = [sum(1 for i in idx if left[i] is not None and left[i] <= m) / len(idx) for m in marks]
        print(name.ljust(14) + f"{len(idx):7d}" + "".join(f"{x:10.4f}" for x in frac))
    with open(out, "w", newline="") as fo:
        w = csv.writer(fo)
        w.writerow(["particle", "impact_lost", "site", "outer", "beams", "depth_d"])
        for i in range(n):
            if left[i] is not None:
                w.writerow([i, left[i], site[i], int(s["outer"][i]), beams[i], f"{depth[i]:.3f}"])


if __name__ == "__main__":
    main()
