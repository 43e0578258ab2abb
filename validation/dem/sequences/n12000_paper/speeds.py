#!/usr/bin/env python3
"""The sequence speeds of the 12,000-particle study from its refined v_f (issue 32 item 2):
0.10-0.30 v_f, 0.02 v_f apart over 0.13-0.25, two above to bracket v_c (paper 0.224 v_f).
Reads vf/phases_summary.json, writes speeds.txt (the --v0 list) and speeds.json."""
import json, pathlib, sys
d = pathlib.Path(__file__).resolve().parent
s = json.load(open(d / "vf" / "phases_summary.json"))
vf = s["v_f"]["value"]
fractions = [0.10, 0.13, 0.15, 0.17, 0.19, 0.21, 0.23, 0.25, 0.28, 0.32]
speeds = [round(f * vf, 3) for f in fractions]
(d / "speeds.txt").write_text(",".join(str(v) for v in speeds) + "\n")
json.dump({"v_f": s["v_f"], "fractions_of_v_f": fractions, "speeds_m_per_s": speeds},
          open(d / "speeds.json", "w"), indent=2)
print("v_f", s["v_f"], "->", speeds)
