#!/usr/bin/python3
"""Does the density term's (rho - 1)/sqrt(rho) hold between rho_h/rho_l = 1.9 and 3.16 in segflow's DEM?

Reads the shear-cell runs of run_density_ratio.sh (density_ratio/rho<R>_U<U>_s<seed>.json) and
the stored ratio-2 seed-1 runs (dem/U<U>.json). Each run reports
  rescaled = |w_s| / sqrt(g d) * sqrt(rho) / (rho - 1)
(the scene's segregation_velocity_rescaled, Fig. 4.5(b)); Eq. 4-9's form makes it a function of I
alone, so at one wall speed it must not depend on the ratio. Per ratio it pools the runs at both U
(weighted by 1/SE^2 after dividing by the ratio-2 mean at the same U, so I differences cancel) and
prints the ratio of 3.16 to 1.9, with what other forms would give: w ~ (rho - 1) [drag-like, no
inertia] -> sqrt(3.16/1.9) = 1.29; w ~ (rho - 1)/rho -> 0.78. Writes density_ratio.json.
"""
import glob
import json
import math
import os
import re

HERE = os.path.dirname(os.path.abspath(__file__))


def runs():
    out = []
    for f in sorted(glob.glob(os.path.join(HERE, "density_ratio", "rho*_U*_s*.json"))):
        m = re.search(r"rho(\d+)_U([\d.]+)_s(\d+)\.json$", f)
        out.append((f, float(m.group(2)), int(m.group(3))))
    for U in ("0.7", "1.2"):
        out.append((os.path.join(HERE, "dem", f"U{U}.json"), float(U), 1))
    rows = []
    for f, U, seed in out:
        j = json.load(open(f))
        w, se = j["segregation_velocity"], j["segregation_velocity_se"]
        resc = j["segregation_velocity_rescaled"]
        rows.append({"file": os.path.relpath(f, HERE), "U": U, "seed": seed, "rho_ratio": j["density_ratio"],
                     "I": j["inertia_number"], "w_s": w, "w_s_se": se, "rescaled": resc,
                     "rescaled_se": resc * se / abs(w), "sinks": w < 0})
    return rows


def pooled(vals):
    wsum = sum(1 / s ** 2 for _, s in vals)
    m = sum(v / s ** 2 for v, s in vals) / wsum
    return m, math.sqrt(1 / wsum)


def main():
    rows = runs()
    for r in rows:
        print(f"{r['file']:34s} U {r['U']:.1f} ratio {r['rho_ratio']:.2f} I {r['I']:.3f} w_s {r['w_s']:+.5f} +- {r['w_s_se']:.5f} "
              f"rescaled {r['rescaled']:.5f} +- {r['rescaled_se']:.5f}")
    ref = {U: pooled([(r["rescaled"], r["rescaled_se"]) for r in rows if r["U"] == U and abs(r["rho_ratio"] - 2) < 0.01])
           for U in (0.7, 1.2)}
    res = {}
    for ratio in sorted({round(r["rho_ratio"], 2) for r in rows}):
        vals = [(r["rescaled"] / ref[r["U"]][0], r["rescaled_se"] / ref[r["U"]][0]) for r in rows
                if abs(r["rho_ratio"] - ratio) < 0.01]
        res[ratio] = pooled(vals) + (len(vals),)
        print(f"ratio {ratio:.2f}: rescaled / ratio-2 mean = {res[ratio][0]:.3f} +- {res[ratio][1]:.3f} ({len(vals)} runs)")
    hi, lo = res[max(res)], res[min(res)]
    q = hi[0] / lo[0]
    q_se = q * math.hypot(hi[1] / hi[0], lo[1] / lo[0])
    print(f"rescaled(3.16) / rescaled(1.9) = {q:.3f} +- {q_se:.3f}: Eq. 4-9's (rho-1)/sqrt(rho) -> 1; "
          f"(rho-1) -> {math.sqrt(max(res) / min(res)):.3f}; (rho-1)/rho -> {math.sqrt(min(res) / max(res)):.3f}")
    with open(os.path.join(HERE, "density_ratio.json"), "w") as f:
        json.dump({"what": "density term's ratio dependence in segflow's DEM shear cell (validation/fit/density_ratio.py)",
                   "runs": rows, "by_ratio": {str(k): {"rescaled_over_ratio2": v[0], "se": v[1], "runs": v[2]} for k, v in res.items()},
                   "ratio_3p16_over_1p9": q, "ratio_se": q_se}, f, indent=1)
        f.write("\n")


if __name__ == "__main__":
    main()
