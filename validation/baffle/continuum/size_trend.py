#!/usr/bin/env python3
"""Table of size_trend.sh: the continuum's period-mean IS at the DEM size points against the size
closure's prefactor A, and the A at which it meets the DEM (linear interpolation in A between the
bracketing runs). Writes size_trend.md."""
import glob
import json
import os
import re
import sys

here = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, here)
from compare import dem_from_rev3  # noqa: E402  (the DEM reference of compare.md)

rows = {}
for p in glob.glob(os.path.join(here, "size_trend", "*_A*.json")):
    run, a = re.match(r"(.+)_A([0-9.]+)\.json", os.path.basename(p)).groups()
    c = json.load(open(p))
    rows.setdefault(run, []).append((float(a), c["periodic"]["IS_period_mean"], c["regime"]["Peclet"],
                                     c["regime"]["w_s_mid_m_per_s"], c["regime"]["D_mid_m2_per_s"]))
with open(os.path.join(here, "size_trend.md"), "w") as f:
    f.write("| run | DEM IS from rev 3 | DEM random | A: continuum IS_period_mean (Pe) | A matching the DEM | Pe there |\n|---|---|---|---|---|---|\n")
    for run in sorted(rows, key=lambda r: float(r.rsplit("_rpm", 1)[1])):
        d = json.load(open(os.path.join(os.path.dirname(here), run + ".json")))
        ref = dem_from_rev3(d)[0]
        pts = sorted(rows[run])
        hit, pe_hit = "outside the range", float("nan")
        for (a0, i0, p0, *_), (a1, i1, p1, *_) in zip(pts, pts[1:]):
            if (i0 - ref) * (i1 - ref) <= 0 and i0 != i1:
                s = (ref - i0) / (i1 - i0)
                hit, pe_hit = "%.3f" % (a0 + s * (a1 - a0)), p0 + s * (p1 - p0)
        f.write("| %s | %.3f | %.3f | %s | %s | %.2f |\n" % (
            run, ref, d["IS_random_mixing"], ", ".join("%g: %.3f (%.2f)" % (a, i, p) for a, i, p, *_ in pts), hit, pe_hit))
print(open(os.path.join(here, "size_trend.md")).read())
