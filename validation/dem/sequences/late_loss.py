#!/usr/bin/env python3
"""Late mass loss of the residue per speed, from a sweep's sequences.csv (or its task files).

For every speed: the mean m_r over its sequences at impacts 100, 200, 300, 400 (a destroyed
sequence keeps its last mass, as `analyze` does) and the loss between the last two; a residue
that loses less than 1 % of the body per 100 impacts at the end has levelled off (the
"late-loss" reading of the abrasion phase, beside `analyze`'s fit of m_r^a = A (v_c - v0)^beta).

    validation/dem/sequences/late_loss.py SWEEP_DIR [--csv OUT.csv]
"""
import csv, glob, json, os, sys
from collections import defaultdict


def rows_of(d):
    p = os.path.join(d, "sequences.csv")
    if os.path.exists(p):
        with open(p) as f:
            for r in csv.DictReader(f):
                yield float(r["v0"]), int(r["sample"]), int(r["impact"]), float(r["m_r"])
        return
    for t in glob.glob(os.path.join(d, "tasks", "*.json")):
        j = json.load(open(t))
        for r in j["rows"]:
            yield r["v0"], r["sample"], r["impact"], r["m_r"]


def main():
    d = sys.argv[1]
    seqs = defaultdict(dict)
    for v0, s, n, m in rows_of(d):
        seqs[(v0, s)][n] = m
    marks = [100, 200, 300, 400]
    by_speed = defaultdict(list)
    for (v0, s), curve in seqs.items():
        last = max(curve)
        by_speed[v0].append([curve[min(k, last)] for k in marks])
    out = [["v0", "sequences"] + [f"m_r_{k}" for k in marks] + ["loss_300_400"]]
    for v0 in sorted(by_speed):
        c = by_speed[v0]
        mean = [sum(x[i] for x in c) / len(c) for i in range(len(marks))]
        out.append([f"{v0:.2f}", len(c)] + [f"{m:.4f}" for m in mean] + [f"{mean[2] - mean[3]:.4f}"])
    w = csv.writer(sys.stdout)
    w.writerows(out)
    if "--csv" in sys.argv:
        with open(sys.argv[sys.argv.index("--csv") + 1], "w", newline="") as f:
            csv.writer(f).writerows(out)


if __name__ == "__main__":
    main()
