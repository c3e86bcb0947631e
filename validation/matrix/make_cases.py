#!/usr/bin/env python3
"""Write the continuum case of every matrix point, cases/matrix_<id>.toml, from points.csv and the
calibration run's DEM reference (issue 12 §2: the continuum predicts, it is not told).

Per point, taken from the point itself (what a user knows before running anything):
  drum diameter 2 R = 2 x 10 d1, RPM, species (d, rho), c0 = 1 - species2_fraction (c is the
  species-1 fraction), the IS boxes (3 d1), the fill of the settled bed (the amount of material,
  the scene's settled-bed fill: geometry, not flow).
Calibrated ONCE, from the run named by CALIBRATION (glass/steel, 10 RPM, fill 0.5), and used by
every point: the dynamic angle theta_c (the scene's plateau of the fitted free-surface angle) and
the static angle theta_s that makes Eq. 3-3,
  gamma_dot = M sqrt(g sin(theta - theta_s) / (d cos theta_s)),  M = 1.36,
reproduce that run's measured layer shear rate with its d = 3 mm.
Angle law (--angle-law, default mu-of-I): each point's dynamic angle is solved by the continuum
from the layer's balance tan theta = mu_0 + b I_mid (flow.angle_law = "mu-of-I",
src/continuum/layer_angle.hpp), with b = d mu/d I of segflow's DEM shear cell (the 7 confined runs
of validation/fit/dem, unweighted least squares of mu_core against I) and mu_0 = tan theta_c -
b I_mid(calibration run), so the calibration run is reproduced and the other points' theta and
gamma_dot follow from their own RPM, fill and mean diameter. "given": theta_c at every point (the
session-5 matrix: one gamma_dot per mean diameter for every RPM).
Diffusion (--k-d, default dem-msd): Savage's D = k_D gamma_dot d^2 with k_D measured in the same
calibration run from its particles' mean-squared displacement normal to the surface
(validation/matrix/msd_chain.sh + msd.py -> dem/<CALIBRATION>.msd.json: 0.0277 +- 0.0035 against
Savage's 0.042); "savage": the model's default 0.042.
Everything else is the default closure set (closure.model = rheology, parameter set dem-fit).
Usage: make_cases.py [--exchange thin-layer|mass-consistent] [--angle-law mu-of-I|given] [--out-dir cases]
(--exchange unset: the default exchange)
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
PACKING = 0.55  # flow.packing_fraction default: the layer pressure of the continuum
SHEAR_CELL_RUNS = ["U0.15", "U0.25", "U0.4", "U0.7", "U1.2", "U2.0", "U2.4"]  # confined (validation/fit/NOTES.md)


def points():
    with open(os.path.join(HERE, "points.csv")) as f:
        return list(csv.DictReader(f))


def reference(pid):
    with open(os.path.join(HERE, "dem", pid + ".json")) as f:
        return json.load(f)


def eq33(theta, theta_s, d):
    return M * math.sqrt(G * math.sin(theta - theta_s) / (d * math.cos(theta_s)))


def half_chord(fill, R):
    lo, hi = 0.0, 2.0 * math.pi  # f = (Theta - sin Theta) / (2 pi) rises monotonically with Theta
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if (mid - math.sin(mid)) / (2.0 * math.pi) < fill else (lo, mid)
    return R * math.sin(0.25 * (lo + hi))


def mid_inertia(theta, theta_s, d, omega, L):
    """I at mid-depth of the layer, as src/continuum/layer_angle.cpp forms it."""
    gdot = eq33(theta, theta_s, d)
    delta0 = L * math.sqrt(omega / gdot)
    return gdot * d / math.sqrt(PACKING * G * math.cos(theta) * 0.5 * delta0)


def mu_slope():
    """d mu/d I of the DEM shear cell: unweighted least squares of mu_core on I, with its SE."""
    I, mu = [], []
    for run in SHEAR_CELL_RUNS:
        with open(os.path.join(ROOT, "validation", "fit", "dem", run + ".json")) as f:
            j = json.load(f)
        I.append(j["inertia_number"])
        mu.append(j["mu_core"])
    n = len(I)
    im, mm = sum(I) / n, sum(mu) / n
    sxx = sum((x - im) ** 2 for x in I)
    b = sum((x - im) * (y - mm) for x, y in zip(I, mu)) / sxx
    res = [y - mm - b * (x - im) for x, y in zip(I, mu)]
    return b, math.sqrt(sum(r * r for r in res) / (n - 2) / sxx)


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
    theta_s = 0.5 * (lo + hi)
    omega = 2.0 * math.pi * float(ref["dem_case"]["tumbler"]["rpm"]) / 60.0
    I_c = mid_inertia(theta, theta_s, D1, omega, half_chord(s["fill"], R_D * D1))
    b, b_se = mu_slope()
    msd_path = os.path.join(HERE, "dem", CALIBRATION + ".msd.json")
    msd = json.load(open(msd_path)) if os.path.exists(msd_path) else None
    return {"run": CALIBRATION, "k_D_msd": msd["k_D"] if msd else None, "k_D_msd_se": msd["k_D_se"] if msd else None,
            "dynamic_angle_deg": math.degrees(theta), "static_angle_deg": math.degrees(theta_s),
            "shear_rate_1_per_s": gdot, "shear_rate_se_1_per_s": s["layer_shear_rate_se"], "d_m": D1,
            "I_mid": I_c, "mu_slope": b, "mu_slope_se": b_se, "mu_slope_from": "validation/fit/dem/{" +
            ",".join(SHEAR_CELL_RUNS) + "}.json: mu_core on inertia_number", "mu_0": math.tan(theta) - b * I_c}


def flow_lines(cal, law):
    if law == "given":
        return f"dynamic_angle = {cal['dynamic_angle_deg']:.3f}\nstatic_angle = {cal['static_angle_deg']:.3f}"
    return (f"static_angle = {cal['static_angle_deg']:.6f}\nangle_law = \"mu-of-I\"\n"
            f"mu_0 = {cal['mu_0']:.10f}\nmu_slope = {cal['mu_slope']:.6f}")


def case_text(p, fill, cal, exchange, law, kd):
    x, r = float(p["species2_fraction"]), float(p["d_ratio"])
    d2 = r * D1
    exchange_line = "" if exchange is None else f'\nlayer_exchange = "{exchange}"'
    kd_line = "" if kd == "savage" else (f"\nk_D = {cal['k_D_msd']:.6f}  # the DEM's mean-squared displacement in run "
                                         f"{cal['run']} (validation/matrix/dem/{cal['run']}.msd.json)")
    return f"""# Regression-matrix point {p['id']} ({p['mixture']}, {p['rpm']} RPM, fill {p['fill_target']}): the continuum
# side of validation/matrix (issue 12 §2), written by validation/matrix/make_cases.py; do not edit.
# DEM: cases/matrix_dem.toml with the overrides of points.csv row {p['id']}, reference
# validation/matrix/dem/{p['id']}.json. Role: {p['role']}.
# Geometry from the point: 2 R = 2 x 10 d1, fill = the DEM's settled-bed fill, boxes 3 d1.
# Flow: theta and theta_s calibrated once, from run {cal['run']} (theta = its dynamic angle,
# theta_s such that Eq. 3-3 gives its measured {cal['shear_rate_1_per_s']:.3f} 1/s at d = 3 mm); gamma_dot by Eq. 3-3,
# {"theta = theta_c at every point" if law == "given" else "theta from tan theta = mu_0 + b I_mid (b: DEM shear cell; mu_0: the calibration run)"}.
#   segflow --case cases/matrix_{p['id']}.toml --json
[case]
title = "matrix {p['id']}: {p['mixture']}, {p['rpm']} RPM, fill {fill:.4f}"

[geometry]
kind = "tumbler"
diameter = {2 * R_D * D1:.6g}
fill = {fill:.4f}

[flow]
rpm = {float(p['rpm']):g}
{flow_lines(cal, law)}{exchange_line}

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
model = "savage"{kd_line}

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
    ap.add_argument("--angle-law", default="mu-of-I", choices=["mu-of-I", "given"])
    ap.add_argument("--k-d", default="dem-msd", choices=["dem-msd", "savage"])
    ap.add_argument("--out-dir", default=os.path.join(ROOT, "cases"))
    a = ap.parse_args()
    cal = calibrate()
    if a.k_d == "dem-msd" and cal["k_D_msd"] is None:
        raise SystemExit(f"--k-d dem-msd: no dem/{CALIBRATION}.msd.json (run msd_chain.sh and msd.py first)")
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
            f.write(case_text(p, fill, cal, a.exchange, a.angle_law, a.k_d))
    print(json.dumps(cal))


if __name__ == "__main__":
    main()
