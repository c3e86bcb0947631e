#!/usr/bin/python3
"""The matrix's DEM steady IS: the last third of each run, at least two revolutions (dem/<id>.json ->
dem/<id>.steady.json; 12-revolution runs: revolutions 8-12).

Why not the scene's MSER plateau (the `steady` block of dem/<id>.json): from a mixed start the matrix
runs (5-7 revolutions, the cost the shared machine allowed) are still rising slowly, and MSER keeps
the rise in its window (glass/steel 10 RPM: window from revolution 1.8, drift +0.006 +- 0.002 per
revolution; acetate/glass 17 RPM: from 1.1, drift +0.022 +- 0.003, mean 0.220 against 0.246 over
the last two revolutions). The last two revolutions are the nearest a run gets to its steady state;
their drift is reported so a point still rising is visible.
SE = max(autocorrelation-time SE (Sokal window), half-revolution batch-means SE), as
validation/tumbler_dem/make_reference.py does for the whole window.
Usage: late_window.py [--dir FOLDER (dem; dem_seedN for other seeds)] ID ...
"""
import importlib.util
import json
import math
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
spec = importlib.util.spec_from_file_location("mr", os.path.join(HERE, "..", "tumbler_dem", "make_reference.py"))
mr = importlib.util.module_from_spec(spec)
spec.loader.exec_module(mr)
MIN_REVS = 2.0


def window_revolutions(revs):
    return max(MIN_REVS, revs / 3.0)


def steady(ref):
    s = ref["series"]
    t, IS, ISn = s["t_s"], s["IS"], s["IS_normalized"]
    revs = ref["dem_summary"]["revolutions"]
    T = t[-1] / revs
    t0 = t[-1] - window_revolutions(revs) * T
    per_rev = ref["dem_case"]["tumbler"]["samples_per_revolution"]
    st = mr.window_stats(t, IS, t0, t[-1], per_rev // 2)
    stn = mr.window_stats(t, ISn, t0, t[-1], per_rev // 2)
    w = [(tt, v) for tt, v in zip(t, IS) if tt >= t0 - 1e-9]
    tm = sum(p[0] for p in w) / len(w)
    vm = sum(p[1] for p in w) / len(w)
    sxx = sum((p[0] - tm) ** 2 for p in w)
    slope = sum((p[0] - tm) * (p[1] - vm) for p in w) / sxx
    res = [p[1] - vm - slope * (p[0] - tm) for p in w]
    s_res = math.sqrt(sum(r * r for r in res) / (len(res) - 2))
    slope_se = s_res * math.sqrt(mr.tau_int(res)[0] / sxx)
    wr = window_revolutions(revs)
    drift, drift_se = slope * T, slope_se * T
    return {"what": "DEM steady IS of the matrix: mean over the last third of the run, >= 2 revolutions "
                    "(validation/matrix/late_window.py)",
            "window_revolutions": [revs - wr, revs],
            "plateau": abs(drift) * wr < st["se"], "IS": st["mean"], "IS_se": st["se"], "IS_raw_window": st,
            "IS_normalized": stn["mean"], "IS_normalized_se": stn["se"],
            "IS_drift_per_revolution": drift, "IS_drift_se_per_revolution": drift_se,
            "mser": {k: ref["steady"][k] for k in ("IS", "IS_se", "window_revolutions", "IS_drift_per_revolution",
                                                     "IS_drift_se_per_revolution")}}


def main():
    args = sys.argv[1:]
    folder = "dem"
    if args[:1] == ["--dir"]:
        folder, args = args[1], args[2:]
    for pid in args:
        ref = json.load(open(os.path.join(HERE, folder, pid + ".json")))
        out = steady(ref)
        with open(os.path.join(HERE, folder, pid + ".steady.json"), "w") as f:
            json.dump(out, f, indent=1)
            f.write("\n")
        print(f"{pid}: window {out['window_revolutions'][0]:.1f}-{out['window_revolutions'][1]:.1f} rev IS {out['IS']:.4f} +- {out['IS_se']:.4f}, drift {out['IS_drift_per_revolution']:+.4f} +- "
              f"{out['IS_drift_se_per_revolution']:.4f}/rev, plateau {out['plateau']}; MSER {ref['steady']['IS']:.4f} +- {ref['steady']['IS_se']:.4f}")


if __name__ == "__main__":
    main()
