#!/usr/bin/env python3
"""Mean m_r, c/a, b/a, S/S0 per speed at chosen impacts, and the late loss, of one or more
`dem sweep` directories (their sequences.csv), beside each other.
Usage: table.py DIR [DIR ...]   (e.g. run run_low ../n12000_offset_healed/run)"""
import csv
import statistics as st
import sys
from collections import defaultdict

AT = (1, 10, 50, 100, 200, 300, 400)


def load(d):
    g = defaultdict(dict)
    for r in csv.DictReader(open(f"{d}/sequences.csv")):
        g[float(r["v0"])].setdefault(r["sample"], {})[int(r["impact"])] = r
    return g


def mean_at(seqs, n, key):
    v = [float(s[n][key]) for s in seqs.values() if n in s]
    return (st.mean(v), st.stdev(v) / len(v) ** 0.5 if len(v) > 1 else 0.0, len(v))


for d in sys.argv[1:]:
    for v0, seqs in sorted(load(d).items()):
        print(f"{d}  v0 = {v0:.2f} m/s, {len(seqs)} sequences")
        for n in AT:
            m = mean_at(seqs, n, "m_r")
            if m[2] == 0:
                continue
            c, b, s = (mean_at(seqs, n, k)[0] for k in ("c_over_a", "b_over_a", "S_over_S0"))
            print(f"  N = {n:4d}: m_r = {m[0]:.4f} ± {m[1]:.4f}, c/a = {c:.3f}, b/a = {b:.3f}, S/S0 = {s:.3f}")
        last = max(max(s) for s in seqs.values())
        q = last - last // 4
        lost = [1 - float(s[last]["m_r"]) / float(s[q]["m_r"]) for s in seqs.values() if last in s and q in s]
        if lost:
            print(f"  lost over the last quarter ({q}..{last}): {st.mean(lost):.4f} of the residue")
