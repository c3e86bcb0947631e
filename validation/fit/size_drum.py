#!/usr/bin/python3
"""The size term's I-dependence from segflow's DEM baffled drum (issue 12, session 8).

The shear-cell size intruders (validation/fit/size/) sit at one I (0.34), so they fix the size
term's prefactor A but not how it changes with I. The DEM baffled drum (helper D,
validation/baffle/size_rpm{8,16,32}.json, r = 0.75, the same 3 mm glass at 8, 16, 32 RPM; mid-layer
I 0.30, 0.46, 0.57) needs A = 0.99 / 0.68 / 0.57 at the thesis' I-dependence
(validation/baffle/continuum/size_trend.md). This script fits the saturation A -> A / (1 + A_I I)
(models/rheology_size.cpp says why this form) to those drum runs:
  for each A_I in the grid: A and C are refitted to the shear-cell intruders at that A_I
  (`segflow calibrate --points validation/fit/dem_calibration_points.csv --fix A_I=X`), so the term
  still matches the shear cell, and the continuum baffled drum (cases/tumbler_baffle.toml with each
  DEM run's RPM, fill, angle and shear rate, as validation/baffle/continuum/size_trend.sh) gives its
  period-mean IS; chi2(A_I) = sum ((IS_c - IS_DEM) / SE)^2 over the r = 0.75 runs, with IS_DEM the
  mean of the per-revolution IS from revolution 4 on (as validation/baffle/continuum/compare.py) and
  SE = s / sqrt(n), s the per-revolution SD pooled over the five runs (16 RPM: the 12-revolution
  size075long_rpm16).
The minimum and its SE (chi2 parabola, Delta chi2 = max(1, chi2_red)) go to size_drum.json; the
r = 0.6 pair (16, 32 RPM) is a check that is not fitted.
Usage: size_drum.py [build/segflow] [A_I ... | --analyse (refit the stored grid)]   (5 continuum runs of 10-40 s per A_I)
"""
import json
import math
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
BAFFLE = os.path.join(ROOT, "validation", "baffle")
FIT = ["size_rpm8", "size075long_rpm16", "size_rpm32"]
CHECK = ["size060_rpm16", "size060_rpm32"]
GRID = [0.0, 2.0, 5.0, 10.0, 20.0]


def per_revolution(run):
    return json.load(open(os.path.join(BAFFLE, run + ".json")))["IS_per_revolution"][3:]


def dem_is(runs):
    """Mean from revolution 4 on; SE = s / sqrt(n) with s the per-revolution SD pooled over the runs
    (the 32 RPM run has one revolution there, so it has no SD of its own)."""
    ss, dof = 0.0, 0
    for r in runs:
        x = per_revolution(r)
        m = sum(x) / len(x)
        ss += sum((v - m) ** 2 for v in x)
        dof += len(x) - 1
    s = math.sqrt(ss / dof)
    out = {}
    for r in runs:
        x = per_revolution(r)
        out[r] = (sum(x) / len(x), s / math.sqrt(len(x)), len(x))
    return out, s, dof


def conditions(run):
    out = subprocess.run([sys.executable, os.path.join(BAFFLE, "continuum", "dem_conditions.py"),
                          os.path.join(BAFFLE, run + ".json")], check=True, capture_output=True, text=True)
    return out.stdout.split()


def refit_size(exe, A_I, tmp):
    prefix = os.path.join(tmp, f"cal_{A_I:g}")
    subprocess.run([exe, "calibrate", "--points", os.path.join(HERE, "dem_calibration_points.csv"), "--name", "x",
                    "--fix", f"A_I={A_I:g}", "--out", prefix], check=True, capture_output=True, text=True)
    closure = {}
    section = None
    for line in open(prefix + ".toml"):
        line = line.split("#")[0].strip()
        if line.startswith("["):
            section = line
        elif section == "[closure]" and "=" in line:
            k, v = (s.strip() for s in line.split("=", 1))
            closure[k] = float(v)
    return closure


def continuum_is(exe, run, closure, tmp):
    rpm, fill, theta, gdot, rho1, rho2, d1, d2 = conditions(run)
    sets = {"flow.rpm": rpm, "geometry.fill": fill, "flow.dynamic_angle": theta, "flow.shear_rate": gdot,
            "species1.rho": rho1, "species2.rho": rho2, "species1.d": d1, "species2.d": d2,
            "closure.A": repr(closure["A"]), "closure.C": repr(closure["C"]), "closure.A_I": repr(closure["A_I"])}
    cmd = [exe, "--case", "tumbler_baffle", "--quiet", "--json", "--no-plots", "--out", os.path.join(tmp, "run.h5")]
    for k, v in sets.items():
        cmd += ["--set", f"{k}={v}"]
    out = subprocess.run(cmd, check=True, capture_output=True, text=True, cwd=ROOT)
    j = json.loads(out.stdout)
    return j["periodic"]["IS_period_mean"], j["regime"]


def parabola_min(xs, ys):
    """Minimum of the parabola through the three lowest-chi2 neighbours, and its curvature."""
    i = min(range(1, len(xs) - 1), key=lambda k: ys[k - 1] + ys[k] + ys[k + 1])
    (x0, x1, x2), (y0, y1, y2) = xs[i - 1:i + 2], ys[i - 1:i + 2]
    den = (x0 - x1) * (x0 - x2) * (x1 - x2)
    a = (x2 * (y1 - y0) + x1 * (y0 - y2) + x0 * (y2 - y1)) / den
    b = (x2 ** 2 * (y0 - y1) + x1 ** 2 * (y2 - y0) + x0 ** 2 * (y1 - y2)) / den
    return -b / (2 * a), a


def main():
    exe = os.path.abspath(sys.argv[1]) if len(sys.argv) > 1 else os.path.join(ROOT, "build", "segflow")
    grid = (["analyse"] if sys.argv[2:] == ["--analyse"] else [float(v) for v in sys.argv[2:]]) or GRID
    dem, s_rev, s_dof = dem_is(FIT + CHECK)
    rows = []
    if grid == ["analyse"]:  # re-analyse the stored grid
        rows = json.load(open(os.path.join(HERE, "size_drum.json")))["grid"]
        grid = [r["A_I"] for r in rows]
    with tempfile.TemporaryDirectory() as tmp:
        for A_I in (grid if not rows else []):
            cl = refit_size(exe, A_I, tmp)
            row = {"A_I": A_I, "A": cl["A"], "C": cl["C"], "IS": {}, "I_mid": {}}
            for run in FIT + CHECK:
                IS, reg = continuum_is(exe, run, cl, tmp)
                row["IS"][run] = IS
                row["I_mid"][run] = [reg.get("I_min"), reg.get("I_max")]
            rows.append(row)
            print(f"A_I {A_I:g}: A {cl['A']:.4f} C {cl['C']:.4f}  " +
                  "  ".join(f"{r} {row['IS'][r]:.4f} (DEM {dem[r][0]:.4f})" for r in FIT + CHECK), flush=True)
    for row in rows:
        row["chi2"] = sum(((row["IS"][r] - dem[r][0]) / dem[r][1]) ** 2 for r in FIT)
    stored = os.path.join(HERE, "size_drum.json")
    if os.path.exists(stored):  # new grid values join the stored ones
        new = {r["A_I"] for r in rows}
        rows += [r for r in json.load(open(stored))["grid"] if r["A_I"] not in new]
    rows.sort(key=lambda r: r["A_I"])
    for row in rows:
        row["chi2"] = sum(((row["IS"][r] - dem[r][0]) / dem[r][1]) ** 2 for r in FIT)
    xs, ys = [r["A_I"] for r in rows], [r["chi2"] for r in rows]
    best, curv = parabola_min(xs, ys)
    dof = len(FIT) - 1
    chi2_min = min(ys)
    scale = max(1.0, chi2_min / dof) if dof > 0 else 1.0
    se = math.sqrt(scale / curv) if curv > 0 else float("nan")
    out = {"what": "size term's saturation A_I (A -> A/(1 + A_I I)) fitted to the DEM baffled drum's size runs "
                   "(validation/fit/size_drum.py); A, C refitted to the shear cell at every A_I",
           "dem": {r: {"IS": dem[r][0], "IS_se": dem[r][1], "revolutions_in_window": dem[r][2]} for r in dem},
           "per_revolution_sd": s_rev, "per_revolution_sd_dof": s_dof, "fit_runs": FIT, "check_runs": CHECK,
           "grid": rows, "A_I": best, "A_I_se": se, "A_I_shipped": round(best, 1), "chi2_min_grid": chi2_min, "dof": dof,
           "se_scale": scale, "command": "validation/fit/size_drum.py build/segflow " + " ".join(f"{g:g}" for g in xs)}
    with open(os.path.join(HERE, "size_drum.json"), "w") as f:
        json.dump(out, f, indent=1)
        f.write("\n")
    print(f"A_I = {best:.3f} +- {se:.3f} (chi2 min on the grid {chi2_min:.2f}, dof {dof})")


if __name__ == "__main__":
    main()
