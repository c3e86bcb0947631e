#!/usr/bin/env python3
"""Write the continuum case of every matrix point, cases/matrix_<id>.toml, from points.csv and the
calibration run's DEM reference (issue 12 §2: the continuum predicts, it is not told).

Per point, taken from the point itself (what a user knows before running anything):
  drum diameter 2 R = 2 x 10 d1, RPM, species (d, rho), c0 = 1 - species2_fraction (c is the
  species-1 fraction), the IS boxes (3 d1), the fill of the settled bed (the amount of material,
  the scene's settled-bed fill: geometry, not flow).
Calibrated ONCE, from the run named by CALIBRATION (glass/steel, 10 RPM, fill 0.5), and used by
every point: the dynamic angle theta (the scene's MSER plateau of the fitted free-surface
angle) and the static angle theta_s that makes Eq. 3-3,
  gamma_dot = M sqrt(g sin(theta - theta_s) / (d cos theta_s)),  M = 1.36,
reproduce that run's measured layer shear rate with its d = 3 mm. Each point's own gamma_dot then
follows from Eq. 3-3 with its own mean diameter.
Everything else is the default closure set (closure.model = rheology, parameter set dem-fit,
Savage diffusion k_D = 0.042).
Usage: make_cases.py [--exchange thin-layer|mass-consistent] [--out-dir cases]   (unset: the default exchange)
"""
import argparse
import csv
import json
import math
import os

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
CALIBRATION = "gs_r10_f50"
M, G, D1, R_D = 1.36, 9.81, 3e-3, 10.0


def points():
    with open(os.path.join(HERE, "points.csv")) as f:
        return list(csv.DictReader(f))


def reference(pid):
    with open(os.path.join(HERE, "dem", pid + ".json")) as f:
        return json.load(f)


def eq33(theta, theta_s, d):
    return M * math.sqrt(G * math.sin(theta - theta_s) / (d * math.cos(theta_s)))


def calibrate():
    ref = reference(CALIBRATION)
    s = ref["dem_summary"]
    theta = math.radians(s["dynamic_angle"])
    gdot = s["layer_shear_rate"]
    lo, hi = 0.0, theta  # Eq. 3-3 falls monotonically from theta_s = 0 to theta_s = theta
    if not eq33(theta, lo, D1) > gdot:
        raise SystemExit(f"calibration: Eq. 3-3 cannot reach {gdot} 1/s at theta = {math.degrees(theta)} deg")
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if eq33(theta, mid, D1) > gdot else (lo, mid)
    return {"run": CALIBRATION, "dynamic_angle_deg": math.degrees(theta), "static_angle_deg": math.degrees(0.5 * (lo + hi)),
            "shear_rate_1_per_s": gdot, "shear_rate_se_1_per_s": s["layer_shear_rate_se"], "d_m": D1}


def case_text(p, fill, cal, exchange):
    x, r = float(p["species2_fraction"]), float(p["d_ratio"])
    d2 = r * D1
    exchange_line = "" if exchange is None else f'\nlayer_exchange = "{exchange}"'
    return f"""# Regression-matrix point {p['id']} ({p['mixture']}, {p['rpm']} RPM, fill {p['fill_target']}): the continuum
# side of validation/matrix (issue 12 §2), written by validation/matrix/make_cases.py; do not edit.
# DEM: cases/matrix_dem.toml with the overrides of points.csv row {p['id']}, reference
# validation/matrix/dem/{p['id']}.json. Role: {p['role']}.
# Geometry from the point: 2 R = 2 x 10 d1, fill = the DEM's settled-bed fill, boxes 3 d1.
# Flow: theta and theta_s calibrated once, from run {cal['run']} (theta = its dynamic angle,
# theta_s such that Eq. 3-3 gives its measured {cal['shear_rate_1_per_s']:.3f} 1/s at d = 3 mm); gamma_dot by Eq. 3-3.
#   segflow --case cases/matrix_{p['id']}.toml --json
[case]
title = "matrix {p['id']}: {p['mixture']}, {p['rpm']} RPM, fill {fill:.4f}"

[geometry]
kind = "tumbler"
diameter = {2 * R_D * D1:.6g}
fill = {fill:.4f}

[flow]
rpm = {float(p['rpm']):g}
dynamic_angle = {cal['dynamic_angle_deg']:.3f}
static_angle = {cal['static_angle_deg']:.3f}{exchange_line}

[mixture]
c0 = {1.0 - x:g}

[species1]
d = {D1:g}
rho = {float(p['rho1']):g}

[species2]
d = {d2:.6g}
rho = {float(p['rho2']):g}

[closure]
model = "rheology"

[diffusion]
model = "savage"

[initial]
state = "mixed"

[numerics]
cells_across = 28
rtol = 1e-4
atol = 1e-8
steady_tol = 1e-5

[output]
box_size = {3 * D1:g}
"""


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--exchange", default=None, choices=["thin-layer", "mass-consistent"],
                    help="unset: the cases take the default flow.layer_exchange")
    ap.add_argument("--out-dir", default=os.path.join(ROOT, "cases"))
    a = ap.parse_args()
    cal = calibrate()
    with open(os.path.join(HERE, "calibration.json"), "w") as f:
        json.dump(cal, f, indent=1)
        f.write("\n")
    for p in points():
        path = os.path.join(HERE, "dem", p["id"] + ".json")
        if not os.path.exists(path):
            print(f"{p['id']}: no DEM reference yet, skipped")
            continue
        fill = reference(p["id"])["dem_summary"]["fill"]
        with open(os.path.join(a.out_dir, f"matrix_{p['id']}.toml"), "w") as f:
            f.write(case_text(p, fill, cal, a.exchange))
    print(json.dumps(cal))


if __name__ == "__main__":
    main()
