#!/usr/bin/env python3
"""What a baffle cutting the layer does in the DEM (issue 13 §2, brief item 3): per phase bin the
DEM's layer flux over the middle of the chord (|x| < L/2, phase-averaged, validation/baffle/<run>.json)
relative to its period mean, beside where the baffle is (tip and root, surface frame) and the
share of the layer depth it spans. The continuum's thin layer keeps q(x) fixed at every phase
(DERIVATION.md, quasi-steady), so any departure from 1 here is what it does not model.
Usage: validation/baffle/continuum/cut_flux.py RUN...   (default: the size runs). Writes cut_flux.md."""
import json
import math
import os
import sys

here = os.path.dirname(os.path.abspath(__file__))
dem_dir = os.path.dirname(here)
runs = sys.argv[1:] or ["size_rpm8", "size_rpm16", "size_rpm32", "density_rpm16"]
out = ["| run | phase bin | baffle tip (x, y) mm | root (x, y) mm | cut depth share | mid-chord flux / period mean |",
       "|---|---|---|---|---|---|"]
for run in runs:
    p = os.path.join(dem_dir, run + ".json")
    if not os.path.exists(p):
        continue
    ph = json.load(open(p))["phase"]
    xi, fl = ph["profiles"]["xi"], ph["profiles"]["layer_flux"]
    half = max(abs(x) for x in xi) / 2
    mids = []
    for q in fl:
        v = [f for x, f in zip(xi, q) if abs(x) < half and f is not None and not math.isnan(f)]
        mids.append(sum(v) / len(v) if v else float("nan"))
    mean = sum(m for m in mids if not math.isnan(m)) / sum(not math.isnan(m) for m in mids)
    for b, m in enumerate(mids):
        tr = ph["baffle_tip_root"][b]
        out.append("| %s | %d | (%.0f, %.0f) | (%.0f, %.0f) | %.2f | %.2f |" % (
            run, b, tr[0] * 1e3, tr[1] * 1e3, tr[2] * 1e3, tr[3] * 1e3, ph["cut"][b]["depth_fraction"], m / mean))
open(os.path.join(here, "cut_flux.md"), "w").write("\n".join(out) + "\n")
print("\n".join(out))
