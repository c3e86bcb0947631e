#!/usr/bin/python3
"""Does the density term's (rho - 1)/sqrt(rho) hold between rho_h/rho_l = 1.9 and 3.16 in segflow's DEM?

Reads the shear-cell runs of run_density_ratio.sh (density_ratio/rho<R>_U<U>_s<seed>.json) and
the stored ratio-2 seed-1 runs (dem/U<U>.json). Each run reports
  rescaled = |w_s| / sqrt(g d) * sqrt(rho) / (rho - 1)
(the scene's segregation_velocity_rescaled, Fig. 4.5(b)); Eq. 4-9's form makes it a function of I
alone, so at one wall speed it must not depend on the ratio. The generalised form
  |w_s| ~ (rho - 1) / rho^q        (q = closure.rho_power; Eq. 4-9: q = 1/2)
makes rescaled ~ rho^(1/2 - q). Fit: ln(rescaled) = a_U + s ln(rho), one intercept per wall
speed (so I differences cancel), one slope, weights 1/SE_ln^2 (SE_ln = SE(w)/|w|); q = 1/2 - s, its
SE scaled by sqrt(chi2_red) when that exceeds 1. Runs without a fitted intruder (the heavy ones leave
the core before the fit window) are listed and left out. The fit uses the wall speed `--U` (default
1.2 m/s: at 0.7 m/s the 3.16 intruders travel ~2 d before the window starts, so the slow ones are the
ones left to fit, a bias against the high ratio; both are printed). Writes density_ratio.json.
"""
import argparse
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
    rows, skipped = [], []
    for f, U, seed in out:
        j = json.load(open(f))
        w, se = j["segregation_velocity"], j["segregation_velocity_se"]
        if w is None or se is None or not j["intruders_fitted"]:
            skipped.append({"file": os.path.relpath(f, HERE), "U": U, "seed": seed, "rho_ratio": j["density_ratio"],
                            "intruders_fitted": j["intruders_fitted"]})
            continue
        resc = j["segregation_velocity_rescaled"]
        rows.append({"file": os.path.relpath(f, HERE), "U": U, "seed": seed, "rho_ratio": j["density_ratio"],
                     "I": j["inertia_number"], "w_s": w, "w_s_se": se, "rescaled": resc,
                     "rescaled_se": resc * se / abs(w), "intruders_fitted": j["intruders_fitted"]})
    return rows, skipped


def fit_slope(rows):
    """Weighted LSQ of ln(rescaled) on ln(rho) with one intercept per U; returns s, se, chi2_red, n."""
    Us = sorted({r["U"] for r in rows})
    # Normal equations for parameters [a_U..., s]; small, solved by elimination of the intercepts.
    Sw = {U: 0.0 for U in Us}; Sx = dict(Sw); Sy = dict(Sw)
    for r in rows:
        wgt = (abs(r["w_s"]) / r["w_s_se"]) ** 2
        x, y = math.log(r["rho_ratio"]), math.log(r["rescaled"])
        Sw[r["U"]] += wgt; Sx[r["U"]] += wgt * x; Sy[r["U"]] += wgt * y
    num = den = 0.0
    for r in rows:
        wgt = (abs(r["w_s"]) / r["w_s_se"]) ** 2
        xm, ym = Sx[r["U"]] / Sw[r["U"]], Sy[r["U"]] / Sw[r["U"]]
        x, y = math.log(r["rho_ratio"]) - xm, math.log(r["rescaled"]) - ym
        num += wgt * x * y; den += wgt * x * x
    s = num / den
    chi2 = 0.0
    for r in rows:
        wgt = (abs(r["w_s"]) / r["w_s_se"]) ** 2
        a = (Sy[r["U"]] - s * Sx[r["U"]]) / Sw[r["U"]]
        chi2 += wgt * (math.log(r["rescaled"]) - a - s * math.log(r["rho_ratio"])) ** 2
    dof = len(rows) - len(Us) - 1
    chi2_red = chi2 / dof if dof > 0 else float("nan")
    se = math.sqrt(1 / den) * (math.sqrt(chi2_red) if chi2_red > 1 else 1.0)
    return s, se, chi2_red, len(rows)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--U", type=float, default=1.2, help="wall speed of the fit (m/s); 0 = all")
    a = ap.parse_args()
    rows, skipped = runs()
    for r in sorted(rows, key=lambda r: (r["U"], r["rho_ratio"], r["seed"])):
        print(f"{r['file']:34s} U {r['U']:.1f} ratio {r['rho_ratio']:.2f} I {r['I']:.3f} w_s {r['w_s']:+.5f} +- {r['w_s_se']:.5f} "
              f"rescaled {r['rescaled']:.5f} +- {r['rescaled_se']:.5f} ({r['intruders_fitted']} intruders)")
    for s in skipped:
        print(f"{s['file']:34s} U {s['U']:.1f} ratio {s['rho_ratio']:.2f}: no intruder fitted (left out)")
    fits = {}
    for U in sorted({r["U"] for r in rows}) + [0.0]:
        sel = [r for r in rows if U == 0.0 or r["U"] == U]
        if len({round(r["rho_ratio"], 2) for r in sel}) < 2:
            continue
        s, se, chi2_red, n = fit_slope(sel)
        fits[U] = {"slope": s, "slope_se": se, "rho_power": 0.5 - s, "rho_power_se": se, "chi2_red": chi2_red, "runs": n}
        grow = (3.16 / 1.9) ** s
        print(f"U {'all' if U == 0 else U}: rescaled ~ rho^{s:+.3f} +- {se:.3f} ({n} runs, chi2_red {chi2_red:.2f}) -> "
              f"q = {0.5 - s:.3f} +- {se:.3f}; rescaled(3.16)/rescaled(1.9) = {grow:.3f}  "
              f"[Eq. 4-9: q = 0.5 -> 1; (rho-1): q = 0 -> {math.sqrt(3.16 / 1.9):.3f}; (rho-1)/rho: q = 1 -> {math.sqrt(1.9 / 3.16):.3f}]")
    chosen = fits[a.U]
    with open(os.path.join(HERE, "density_ratio.json"), "w") as f:
        json.dump({"what": "density term's ratio dependence in segflow's DEM shear cell (validation/fit/density_ratio.py)",
                   "form": "|w_s| ~ (rho - 1)/rho^q; rescaled = |w_s| sqrt(rho)/(sqrt(g d)(rho - 1)) ~ rho^(1/2 - q)",
                   "fit_U": a.U, "rho_power": chosen["rho_power"], "rho_power_se": chosen["rho_power_se"],
                   "fits_by_U": {("all" if k == 0 else str(k)): v for k, v in fits.items()},
                   "runs": rows, "left_out": skipped}, f, indent=1)
        f.write("\n")


if __name__ == "__main__":
    main()
