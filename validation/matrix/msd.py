#!/usr/bin/python3
"""Diffusivity normal to the flow in a matrix DEM drum's flowing layer, against Savage's k_D.

Reads the checkpoint chain of msd_chain.sh ($MATRIX_WORK/msd_ID/ck_*.h5: every particle's
position and velocity at lags of 1/PER_REV revolution) and measures, for particles in the central
part of the flowing layer, the variance of their displacement normal to the free surface after
removing the mean flow:
  * frame: the scene's fitted surface frame of the first checkpoint (o, e_x downstream, e_y up);
  * "in the layer": |x_s| < XFRAC L, -delta_DEM < y_s < -0.5 d at the start of the lag AND speed
    relative to solid-body rotation > VREL u_s (u_s = the DEM's surface speed) at both ends;
  * the mean flow's normal displacement (v_y = omega x y / delta, and the layer's breathing) is
    removed by subtracting the mean dy of the particle's start bin (x_s in 4 bins, y_s in 1 d bins);
  * MSD(lag) = <dy'^2>; D from the least-squares slope of MSD against lag over lags 2..MAXLAG
    (lag 1 is still partly ballistic at gamma_dot dt ~ 0.4); k_D = D / (gamma_dot d^2) with the
    DEM's own layer shear rate (the scene's dem_summary.layer_shear_rate), as Savage's
    D = k_D gamma_dot d^2 (models/diffusion_models.cpp) reads it;
  * SE: the chain is cut into 4 consecutive blocks of start times, k_D from each, SE = sd/sqrt(4).
Writes dem/ID.msd.json. Usage: msd.py ID [--maxlag 6]. Needs h5dump (hdf5-tools) and numpy.
"""
import argparse
import glob
import json
import math
import os
import sys
import subprocess
import tempfile

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from h5dataset import dataset  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
XFRAC, VREL, NBLOCK = 0.5, 0.1, 4


def time_attr(path):
    txt = subprocess.run(["h5dump", "-a", "time", path], check=True, capture_output=True, text=True).stdout
    return float(txt.split("(0):")[1].split()[0])


def load_chain(pid, work):
    files = sorted(glob.glob(os.path.join(work, "msd_" + pid, "ck_*.h5")))
    if len(files) < 4:
        raise SystemExit(f"{pid}: {len(files)} checkpoints in {work}/msd_{pid}; run msd_chain.sh first")
    X = [dataset(f, "/x").reshape(-1, 3) for f in files]
    V = [dataset(f, "/v").reshape(-1, 3) for f in files]
    t = np.array([time_attr(f) for f in files])
    frame = dataset(files[0], "/scene/frame")
    return t, np.array(X), np.array(V), frame


def msd(pid, work, maxlag):
    ref = json.load(open(os.path.join(HERE, "dem", pid + ".json")))
    s, dc = ref["dem_summary"], ref["dem_case"]
    d = dc["particle"]["d"]
    R = dc["tumbler"]["radius"] * d
    omega = 2 * math.pi * dc["tumbler"]["rpm"] / 60
    delta, gdot, us = s["layer_thickness"], s["layer_shear_rate"], s["surface_speed"]
    t, X, V, fr = load_chain(pid, work)
    o, ex, ey = fr[0:3], fr[3:6], fr[6:9]
    mobile = np.hypot(X[0][:, 0], X[0][:, 1]) < R - 0.3 * d
    Xs = (X - o) @ ex
    Ys = (X - o) @ ey
    L = math.sqrt(max(R * R - (o @ o), 0.0))  # half chord of the frame's line through o (|o| ~ 0)
    vrel = V - np.cross(np.array([0, 0, omega]), X)
    fast = np.linalg.norm(vrel, axis=2) > VREL * us
    K = len(t)
    out = {}
    for lag in range(1, maxlag + 1):
        rows = []  # (block, dy') per sample
        for k in range(K - lag):
            sel = (mobile & fast[k] & fast[k + lag] & (np.abs(Xs[k]) < XFRAC * L) & (Ys[k] > -delta) & (Ys[k] < -0.5 * d))
            if not sel.any():
                continue
            dy = Ys[k + lag][sel] - Ys[k][sel]
            xb = np.floor((Xs[k][sel] / (XFRAC * L) + 1) * 2).astype(int)
            yb = np.floor(-Ys[k][sel] / d).astype(int)
            for key in set(zip(xb, yb)):
                m = (xb == key[0]) & (yb == key[1])
                if m.sum() >= 2:
                    rows += [(min(NBLOCK - 1, k * NBLOCK // (K - lag)), v) for v in dy[m] - dy[m].mean()]
        b = np.array([r[0] for r in rows])
        v = np.array([r[1] for r in rows])
        out[lag] = {"dt_s": float(np.mean(np.diff(t)) * lag), "samples": int(len(v)), "msd": float(np.mean(v * v)),
                    "msd_blocks": [float(np.mean(v[b == j] ** 2)) for j in range(NBLOCK)]}
    lags = list(range(2, maxlag + 1))

    def slope(ys):
        xs = np.array([out[l]["dt_s"] for l in lags])
        ys = np.array(ys)
        return float(np.polyfit(xs, ys, 1)[0])

    D = slope([out[l]["msd"] for l in lags]) / 2
    Db = [slope([out[l]["msd_blocks"][j] for l in lags]) / 2 for j in range(NBLOCK)]
    kD = D / (gdot * d * d)
    kb = [x / (gdot * d * d) for x in Db]
    res = {"what": "diffusivity normal to the flow in the DEM drum's layer (validation/matrix/msd.py)",
           "run": pid, "checkpoints": K, "lag_s": float(np.mean(np.diff(t))), "revolutions_covered": float((t[-1] - t[0]) * omega / (2 * math.pi)),
           "gamma_dot_dem_1_per_s": gdot, "delta_dem_m": delta, "d_m": d, "selection": {"x_frac_of_L": XFRAC, "v_rel_over_u_s": VREL},
           "D_m2_per_s": D, "k_D": kD, "k_D_se": float(np.std(kb, ddof=1) / math.sqrt(NBLOCK)), "k_D_blocks": kb,
           "fit_lags": lags, "msd_by_lag": out}
    with open(os.path.join(HERE, "dem", pid + ".msd.json"), "w") as f:
        json.dump(res, f, indent=1)
        f.write("\n")
    print(f"{pid}: D = {D:.3e} m^2/s, k_D = {kD:.4f} +- {res['k_D_se']:.4f} (gamma_dot {gdot:.2f} 1/s, d {d} m); "
          "MSD/(2 dt d^2 gamma_dot) by lag: " + ", ".join(f"{l}: {out[l]['msd'] / (2 * out[l]['dt_s'] * d * d * gdot):.4f}" for l in out))
    return res


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("id")
    ap.add_argument("--maxlag", type=int, default=6)
    a = ap.parse_args()
    msd(a.id, os.environ.get("MATRIX_WORK", "/tmp/segflow_matrix_dem"), a.maxlag)


if __name__ == "__main__":
    main()
