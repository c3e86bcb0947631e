#!/usr/bin/python3
"""Density segregation at finite concentration in segflow's DEM shear cell, against the closure.

Runs: run_concentration.sh (concentration/rho<R>_F<F>_U<U>_s<seed>.{json,h5}). Usage:
    /usr/bin/python3 validation/fit/concentration.py [--window 4 20] [--blocks 4]
Per run (the .h5, reduced to concentration/<run>.drift.json, which is committed; the .h5 is not) and
then over seeds (concentration.json, concentration.md).

Estimator (the w_s c(1-c) form of Eq. 2-1). With j = w_s c(1-c) the heavy species' flux relative to the
mixture, its mean velocity relative to the mixture is v_h - v_mix = -(1 - c) w_s, i.e. w_s = v_l - v_h,
the species' relative velocity (dilute: the intruder velocity). The heavy grains' heights are stored
every sample (0.05 strain). For every consecutive pair of samples in the window (strain 4-20, after the
compaction) and every heavy grain inside the core (3 d from each wall) at the first one, its vertical
displacement minus the mixture's, v_mix(y) dt = (y - y_b)/H dH (the bed's uniform dilation: the mean
vertical velocity of the mixture is zero in a steady bed, and the gap series gives its change), is
summed; v_h = sum / (count dt). The local heavy fraction in the core is
c = N_core V_h / (phi_core A (b - a)) (phi_core the scene's core solid fraction series), averaged with the
same weights, and w_s = -v_h / (1 - c). The same estimator is applied to the dilute runs (8 intruders,
c ~ 0.03 in the core). Block values (the window cut into --blocks equal strain intervals) show whether
w_s drifts as the bed segregates. SE of a condition = SD of its seeds' w_s / sqrt(n_seeds) (the seeds
are independent realisations); the within-run block SE is printed beside it.

The closure (dem-fit set, models/parameter_sets/dem-fit.toml): w_s = sqrt(g d) z(I) I (rho - 1)/(k rho^q),
q = 1/2, with the run's I. Two readings of I: the scene's I_bulk = gamma_dot d sqrt(rho_bulk/P) (how the
dilute k was fitted), and I_mix = I_bulk sqrt(rho_mean/rho_bulk) (how the tumbler forms I: the mixture
density at c0, src/continuum/tumbler.cpp). The ratio DEM/closure at each fraction, over the dilute one,
is the concentration dependence the closure lacks.
"""
import argparse
import glob
import json
import math
import os
import sys
import re
import subprocess
import tempfile
import tomllib

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from h5dataset import dataset  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
CDIR = os.path.join(HERE, "concentration")
ROOT = os.path.dirname(os.path.dirname(HERE))
D = 0.009        # bulk d (cases/shear_cell_dem.toml)
RHO_B = 1300.0   # bulk density
LX, LZ = 6.0 * D, 5.0 * D   # run_concentration.sh
MARGIN = 3.0 * D
G = 9.81


def reduce_run(h5, window, blocks):
    t = dataset(h5, "/shear_cell/series/t")
    strain = dataset(h5, "/shear_cell/series/strain")
    gap = dataset(h5, "/shear_cell/series/gap")
    phi = dataset(h5, "/shear_cell/series/phi")
    lo = dataset(h5, "/shear_cell/intruders/core_bottom")
    hi = dataset(h5, "/shear_cell/intruders/core_top")
    y = dataset(h5, "/shear_cell/intruders/y").reshape(len(t), -1)
    n_h = y.shape[1]
    y_b = lo - MARGIN  # the bottom wall surface (core_bottom = y_b + margin)
    Vh = math.pi / 6.0 * D ** 3
    edges = np.linspace(window[0], window[1], blocks + 1)
    sums = np.zeros(blocks); cnt = np.zeros(blocks); dts = np.zeros(blocks); csum = np.zeros(blocks)
    for k in range(len(t) - 1):
        if not (window[0] <= strain[k] < window[1]):
            continue
        bi = min(blocks - 1, int(np.searchsorted(edges, strain[k], side="right") - 1))
        dt = t[k + 1] - t[k]
        inc = (y[k] >= lo[k]) & (y[k] <= hi[k])
        n = int(inc.sum())
        if n == 0:
            continue
        H = gap[k]
        dy = y[k + 1][inc] - y[k][inc] - (y[k][inc] - y_b[k]) / H * (gap[k + 1] - gap[k])
        sums[bi] += dy.sum(); cnt[bi] += n; dts[bi] += n * dt
        c_loc = n * Vh / (phi[k] * LX * LZ * (hi[k] - lo[k]))
        csum[bi] += n * c_loc
    win = (strain >= window[0]) & (strain < window[1])
    gd = dataset(h5, "/shear_cell/series/shear_rate")[win]
    Pc = dataset(h5, "/shear_cell/series/pressure_core")[win]
    ok = cnt > 0
    v_blk = np.where(ok, sums / np.where(dts > 0, dts, 1), np.nan)
    c_blk = np.where(ok, csum / np.where(cnt > 0, cnt, 1), np.nan)
    v = sums.sum() / dts.sum()
    c = csum.sum() / cnt.sum()
    ws_blk = -v_blk / (1.0 - c_blk)
    wv = ws_blk[ok]
    return {"heavy_grains": n_h, "window_strain": list(window), "v_heavy": v, "c_core": c, "w_s": -v / (1.0 - c),
            "w_s_block": [float(x) for x in ws_blk], "c_block": [float(x) for x in c_blk],
            "block_edges_strain": [float(x) for x in edges],
            "w_s_block_se": float(np.std(wv, ddof=1) / math.sqrt(len(wv))) if len(wv) > 1 else None,
            "samples_in_core": int(cnt.sum()),
            "shear_rate": float(np.nanmean(gd)), "pressure_core": float(np.nanmean(Pc)), "phi_core": float(np.mean(phi[win])),
            "I_bulk": float(np.nanmean(gd) * D * math.sqrt(RHO_B / np.nanmean(Pc)))}


def closure_params():
    s = tomllib.load(open(os.path.join(ROOT, "models", "parameter_sets", "dem-fit.toml"), "rb"))
    r, c = s["rheology"], s["closure"]
    return {"z_c": r["z_c"], "I_c": r["I_c"], "a_low": r["a_low"], "a_high": r["a_high"], "k": c["k"],
            "beta": c["beta"], "q": c.get("rho_power", 0.5), "k_se": s["standard_error"]["closure"]["k"]}


def closure_ws(I, ratio, p):
    a = p["a_low"] if I <= p["I_c"] else p["a_high"]
    zI = p["z_c"] * p["I_c"] * (I / p["I_c"]) ** (1.0 - a)
    return math.sqrt(G * D) * zI * (ratio - 1.0) / (p["k"] * p["beta"] * ratio ** p["q"])


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--window", nargs=2, type=float, default=[6.5, 14.0])
    ap.add_argument("--blocks", type=int, default=5)
    ap.add_argument("--rereduce", action="store_true", help="reduce every .h5 again (else only new ones)")
    a = ap.parse_args()
    p = closure_params()
    rows = []
    for js in sorted(glob.glob(os.path.join(CDIR, "rho*_F*_P*_U*_s*.json"))):
        if js.endswith(".drift.json"):
            continue
        m = re.search(r"rho(\d+)_F([\d.]+)_P([\d.]+)_U([\d.]+)_s(\d+)\.json$", js)
        rho, F, P, U, seed = (float(m.group(1)), float(m.group(2)), float(m.group(3)), float(m.group(4)),
                              int(m.group(5)))
        h5 = js[:-5] + ".h5"
        dj = js[:-5] + ".drift.json"
        if os.path.exists(h5) and (a.rereduce or not os.path.exists(dj)):
            red = reduce_run(h5, a.window, a.blocks)
            json.dump(red, open(dj, "w"), indent=1)
        if not os.path.exists(dj):
            print(f"{os.path.basename(js)}: no .h5 and no .drift.json, skipped")
            continue
        red = json.load(open(dj))
        j = json.load(open(js))
        ratio = rho / RHO_B
        c_mean = F if F > 0 else red["c_core"]
        rho_mean = RHO_B * (1 - c_mean) + rho * c_mean
        I_b = red["I_bulk"]  # over the estimator's window (the scene's steady window runs past it)
        I_m = I_b * math.sqrt(rho_mean / RHO_B)
        rows.append({"run": os.path.basename(js)[:-5], "rho_ratio": ratio, "F": F, "P_lid": P, "U": U, "seed": seed,
                     "I_bulk": I_b, "I_mix": I_m, "phi": red["phi_core"], "shear_rate": red["shear_rate"],
                     "pressure_core": red["pressure_core"], "scene_w_s": j["segregation_velocity"],
                     "scene_w_s_se": j["segregation_velocity_se"],
                     "w_s": red["w_s"], "c_core": red["c_core"], "w_s_block": red["w_s_block"],
                     "w_s_block_se": red["w_s_block_se"],
                     "closure_bulkI": closure_ws(I_b, ratio, p), "closure_mixI": closure_ws(I_m, ratio, p)})
    groups = {}
    for r in rows:
        groups.setdefault((r["rho_ratio"], r["F"], r["P_lid"], r["U"]), []).append(r)
    summ = []
    for (ratio, F, P, U), rs in sorted(groups.items()):
        w = np.array([r["w_s"] for r in rs])
        n = len(w)
        mean = float(w.mean())
        se = float(w.std(ddof=1) / math.sqrt(n)) if n > 1 else float("nan")
        cb = float(np.mean([r["closure_bulkI"] for r in rs]))
        cm = float(np.mean([r["closure_mixI"] for r in rs]))
        blk = np.nanmean(np.array([r["w_s_block"] for r in rs]), axis=0)
        summ.append({"rho_ratio": ratio, "F": F, "P_lid": P, "U": U, "seeds": n,
                     "pressure_core": float(np.mean([r["pressure_core"] for r in rs])), "w_s": mean, "w_s_se": se,
                     "c_core": float(np.mean([r["c_core"] for r in rs])),
                     "I_bulk": float(np.mean([r["I_bulk"] for r in rs])), "I_mix": float(np.mean([r["I_mix"] for r in rs])),
                     "phi": float(np.mean([r["phi"] for r in rs])),
                     "closure_bulkI": cb, "closure_mixI": cm, "dem_over_closure_bulkI": mean / cb,
                     "dem_over_closure_bulkI_se": se / cb, "w_s_by_block": [float(x) for x in blk]})
    # Ratio to the dilute state of the same density ratio and U.
    for s in summ:
        d0 = [x for x in summ if x["rho_ratio"] == s["rho_ratio"] and x["U"] == s["U"] and x["P_lid"] == s["P_lid"]
              and x["F"] == 0]
        if d0:
            d0 = d0[0]
            s["over_dilute"] = s["w_s"] / d0["w_s"]
            s["over_dilute_se"] = abs(s["over_dilute"]) * math.hypot(s["w_s_se"] / s["w_s"], d0["w_s_se"] / d0["w_s"])
            s["closure_mixI_over_dilute"] = s["closure_mixI"] / d0["closure_bulkI"]
    cal = calibration_protocol(a.rereduce)
    out = {"calibration_protocol_dilute": cal, "estimator": "w_s = -(v_heavy - v_mix)/(1 - c_core) over strain window, heavy grains in the core; SE from seeds",
           "window_strain": a.window, "closure": p, "runs": rows, "conditions": summ}
    json.dump(out, open(os.path.join(HERE, "concentration.json"), "w"), indent=1)
    lines = ["| rho_h/rho_l | F | P_lid, U | seeds | c_core | P_core (Pa) | I_bulk | w_s DEM (mm/s) | / dilute | closure (I_bulk) | closure (I_mix) / dilute closure | DEM / closure(I_bulk) | w_s by block (mm/s) |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for s in summ:
        od = f"{s['over_dilute']:.3f} ± {s['over_dilute_se']:.3f}" if "over_dilute" in s else "-"
        cmd = f"{s['closure_mixI_over_dilute']:.3f}" if "closure_mixI_over_dilute" in s else "-"
        lines.append(f"| {s['rho_ratio']:.2f} | {s['F']:g} | {s['P_lid']:g}, {s['U']:g} | {s['seeds']} | {s['c_core']:.3f} | "
                     f"{s['pressure_core']:.0f} | {s['I_bulk']:.3f} | "
                     f"{1e3*s['w_s']:.2f} ± {1e3*s['w_s_se']:.2f} | {od} | {1e3*s['closure_bulkI']:.2f} | {cmd} | "
                     f"{s['dem_over_closure_bulkI']:.3f} ± {s['dem_over_closure_bulkI_se']:.3f} | "
                     + " ".join(f"{1e3*x:.2f}" for x in s["w_s_by_block"]) + " |")
    open(os.path.join(HERE, "concentration.md"), "w").write("\n".join(lines) + "\n")
    print("\n".join(lines))
    plot(summ)


def calibration_protocol(rereduce, window=(6.0, 10.0)):
    """The dilute runs in the k runs' own protocol (CAL=1 run_concentration.sh: net force from the start,
    upper band, 20 strains): this estimator over strain 6-10, the scene's in-core-track estimate, and the
    closure at the run's I, per (ratio, lid pressure, U). P = 468 Pa at U = 2.4 m/s keeps I near the 117 Pa,
    1.2 m/s runs' (I ~ U/sqrt(P)): the closure says w_s is the same at fixed I, a drag picture
    (w_s ~ Delta rho g d^2 gamma_dot / (mu P)) says P^-1/2, i.e. half."""
    p = closure_params()
    res = {}
    for js in sorted(glob.glob(os.path.join(CDIR, "cal", "rho*_cal_s*.json"))):
        if js.endswith(".drift.json"):
            continue
        m = re.search(r"rho(\d+)_F0_P([\d.]+)_U([\d.]+)_cal", os.path.basename(js))
        key = (float(m.group(1)) / RHO_B, float(m.group(2)), float(m.group(3)))
        h5, dj = js[:-5] + ".h5", js[:-5] + ".drift.json"
        if os.path.exists(h5) and (rereduce or not os.path.exists(dj)):
            json.dump(reduce_run(h5, list(window), 1), open(dj, "w"), indent=1)
        if not os.path.exists(dj):
            continue
        j = json.load(open(js))
        res.setdefault(key, []).append((json.load(open(dj))["w_s"], -j["segregation_velocity"], j["inertia_number"]))
    out = []
    for (ratio, P, U), v in sorted(res.items()):
        w = np.array([x[0] for x in v]); sc = np.array([x[1] for x in v]); I = float(np.mean([x[2] for x in v]))
        n = len(w)
        cl = closure_ws(I, ratio, p)
        out.append({"rho_ratio": ratio, "P_lid": P, "U": U, "seeds": n, "window_strain": list(window), "I": I,
                    "w_s": float(w.mean()), "w_s_se": float(w.std(ddof=1) / math.sqrt(n)),
                    "scene_in_core_tracks": float(sc.mean()), "scene_in_core_tracks_se": float(sc.std(ddof=1) / math.sqrt(n)),
                    "closure": cl, "dem_over_closure": float(w.mean()) / cl,
                    "dem_over_closure_se": float(w.std(ddof=1) / math.sqrt(n)) / cl})
        print(f"k protocol, ratio {ratio:.2f}, P {P:g} Pa, U {U:g} m/s, {n} seeds, I {I:.3f}: w_s (this estimator, "
              f"strain 6-10) {1e3*w.mean():.2f} +- {1e3*w.std(ddof=1)/math.sqrt(n):.2f} mm/s; scene (tracks, strain "
              f"4-20) {1e3*sc.mean():.2f} +- {1e3*sc.std(ddof=1)/math.sqrt(n):.2f}; closure {1e3*cl:.2f}; "
              f"DEM/closure {w.mean()/cl:.3f} +- {w.std(ddof=1)/math.sqrt(n)/cl:.3f}")
    return out


def plot(summ):
    """concentration.png: w_s(F)/w_s(dilute) of the DEM (2 SE bars) and of the closure, both readings of I."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(5.5, 4))
    for ratio, col, lab in ((1.9, "C0", "acetate/glass 1.9"), (3.16, "C3", "glass/steel 3.16")):
        ss = sorted([s for s in summ if abs(s["rho_ratio"] - ratio) < 0.05 and "over_dilute" in s], key=lambda s: s["F"])
        if not ss:
            continue
        d0 = [s for s in ss if s["F"] == 0][0]
        F = [s["c_core"] if s["F"] > 0 else 0.0 for s in ss]
        ax.errorbar(F, [s["over_dilute"] for s in ss], yerr=[2 * s["over_dilute_se"] for s in ss], fmt="o", color=col,
                    capsize=3, label=f"DEM {lab} (2 SE, seeds)")
        ax.plot(F, [s["closure_mixI"] / d0["closure_bulkI"] if s["F"] > 0 else 1.0 for s in ss], "-", color=col,
                label="closure, I with rho_mean (tumbler)")
        ax.plot(F, [s["closure_bulkI"] / d0["closure_bulkI"] for s in ss], ":", color=col,
                label="closure, I with rho_light (the fit)")
    ax.axhline(1.0, color="0.6", lw=0.8)
    ax.set_xlabel("heavy volume fraction in the core c")
    ax.set_ylabel("w_s(c) / w_s(dilute), same cell, P_lid, U")
    ax.set_title("segflow DEM shear cell, CP 117 Pa, U = 1.2 m/s", fontsize=9)
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(HERE, "concentration.png"), dpi=120)


if __name__ == "__main__":
    main()
