#!/usr/bin/python3
"""The regression-matrix table and figure (issue 12 §2): every point's continuum steady IS against
its stored DEM reference, with both layer-bed exchanges (physics.md §8 D2).

For each point of points.csv with a reference dem/<id>.json it runs
  segflow --case cases/matrix_<id>.toml --json --quiet --no-plots --set flow.layer_exchange=<X>
for X = thin-layer, mass-consistent and balanced-depth (session 9; cases written by make_cases.py), the case as it is (the
default exchange), the case with the session-5 kinematics ("given-angle": flow.angle_law = given,
theta = the calibration run's at every point), and the case with Savage's k_D = 0.042 instead of
the DEM-measured one ("savage-kD"), and writes
  results.csv, results.md   the table (DEM IS +- SE, continuum IS, difference, difference / SE,
                            normalised-IS difference, both codes' CPU time, kinematics side by side)
  matrix.png                continuum against DEM IS, y = x, DEM error bars (2 SE)
The DEM's finite-particle noise: each box holds n_b ~ 30 particles, so the DEM IS carries a
binomial variance sum_b c_b (1 - c_b) / n_b / N_boxes on top of the pattern's; the "noise-free"
column subtracts it (c_b from the run's final box concentrations, n_b from the box area, the slice
depth and the settled packing; needs the run's HDF5 in $MATRIX_WORK, cached in dem/<id>.noise.json).
Usage: make_table.py [build/segflow]
"""
import csv
import json
import math
import os
import resource
import subprocess
import sys
import tempfile

import late_window

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
WORK = os.environ.get("MATRIX_WORK", "/tmp/segflow_matrix_dem")
EXCHANGES = ["thin-layer", "mass-consistent", "balanced-depth"]
G, D1 = 9.81, 3e-3


def h5(path, name):
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "d.txt")
        subprocess.run(["h5dump", "-y", "-w", "0", "-o", out, "-d", name, path], check=True, stdout=subprocess.DEVNULL)
        text = open(out).read()
    return [float(v) for v in text.replace("\n", ",").split(",") if v.strip()]


def noise(pid, ref, p):
    cache = os.path.join(HERE, "dem", pid + ".noise.json")
    revs = ref["dem_summary"]["revolutions"]
    if os.path.exists(cache):
        c = json.load(open(cache))
        # session-5 caches carry no revolutions: they belong to the unchanged 5-7 revolution runs
        if abs(c.get("revolutions", revs) - revs) < 1e-6:
            return c
    path = os.path.join(WORK, pid + ".h5")
    if not os.path.exists(path):
        return None
    c = h5(path, "/tumbler/boxes/final_concentration")
    area = h5(path, "/tumbler/boxes/area")
    s = ref["dem_summary"]
    dc = ref["dem_case"]
    lz = dc["tumbler"]["depth"] * D1
    r = float(p["d_ratio"])
    v1 = math.pi / 6 * D1 ** 3 * (1 + dc["tumbler"]["polydispersity"] ** 2)
    var = []
    for cb, a in zip(c, area):
        if not math.isfinite(cb):
            continue
        # particles in the box: solid volume / mean particle volume at the box's volume fraction cb of species 1
        n = a * lz * s["phi_bed"] / (cb * v1 + (1 - cb) * v1 * r ** 3) if r != 1 else a * lz * s["phi_bed"] / v1
        var.append(cb * (1 - cb) / n)
    out = {"boxes": len(var), "binomial_variance": sum(var) / len(var), "revolutions": revs,
           "what": "mean over boxes of c_b (1 - c_b) / n_b from the final box concentrations (make_table.py)"}
    with open(cache, "w") as f:
        json.dump(out, f, indent=1)
        f.write("\n")
    return out


def given_angle_sets():
    cal = json.load(open(os.path.join(HERE, "calibration.json")))
    return ["--set", "flow.angle_law=given", "--set", f"flow.dynamic_angle={cal['dynamic_angle_deg']:.6f}"]


def run_continuum(exe, pid, exchange):
    """exchange None: the case as it is (the default exchange); "given-angle": the case with the
    calibration run's angle at every point. A refused exchange gives None."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    cmd = [exe, "--case", os.path.join(ROOT, "cases", f"matrix_{pid}.toml"), "--json", "--quiet", "--no-plots"]
    extra = ([] if exchange is None else given_angle_sets() if exchange == "given-angle"
             else ["--set", "diffusion.k_D=0.042"] if exchange == "savage-kD" else ["--set", f"flow.layer_exchange={exchange}"])
    out = subprocess.run(cmd + extra, capture_output=True, text=True, cwd=tempfile.gettempdir())
    if out.returncode == 2 and exchange in EXCHANGES:
        print(f"  {pid} {exchange}: refused: {out.stderr.strip().splitlines()[-1]}")
        return None
    out.check_returncode()
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    j = json.loads(out.stdout)
    j["cpu_s"] = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return j


def main():
    exe = os.path.abspath(sys.argv[1]) if len(sys.argv) > 1 else os.path.join(ROOT, "build", "segflow")
    rows = []
    for p in csv.DictReader(open(os.path.join(HERE, "points.csv"))):
        pid = p["id"]
        rp = os.path.join(HERE, "dem", pid + ".json")
        if not os.path.exists(rp):
            continue
        ref = json.load(open(rp))
        sp = os.path.join(HERE, "dem", pid + ".steady.json")
        st, s = (json.load(open(sp)) if os.path.exists(sp) else late_window.steady(ref)), ref["dem_summary"]
        nz = noise(pid, ref, p)
        IS, se = st["IS"], st["IS_se"]
        mp = os.path.join(HERE, "dem", pid + ".multi.json")  # the multi-seed reference (references.py)
        multi = json.load(open(mp)) if os.path.exists(mp) else None
        if multi:
            IS, se = multi["IS"], multi["IS_se"]
        row = {"id": pid, "mixture": p["mixture"], "role": p["role"], "rpm": float(p["rpm"]), "Fr": s["froude"],
               "fill": s["fill"], "boxes": s["boxes"], "IS_dem": IS, "IS_dem_se": se,
               "seeds": multi["realisations"] if multi else 1,
               "IS_dem_seed_runs": " ".join("%.4f" % r["IS"] for r in multi["runs"]) if multi else "%.4f" % st["IS"],
               "IS_dem_seed1": st["IS"], "IS_dem_seed1_se": st["IS_se"],
               "IS_dem_drift_per_rev": st["IS_drift_per_revolution"], "IS_dem_drift_se": st["IS_drift_se_per_revolution"],
               "window_rev": "%.1f-%.1f" % tuple(st["window_revolutions"]), "plateau": st.get("plateau", False),
               "IS_dem_mser": ref["steady"]["IS"], "IS_dem_mser_se": ref["steady"]["IS_se"],
               "mser_window_rev": "%.1f-%.1f" % tuple(ref["steady"]["window_revolutions"]),
               "IS_dem_noise_free": math.sqrt(max(0.0, IS ** 2 - nz["binomial_variance"])) if nz else float("nan"),
               "IS_random_mixing": s["IS_random_mixing"],
               "ISn_dem": st["IS_normalized"] * (IS / st["IS"]),  # seed 1's normalisation, scaled to the mean
               "theta_dem_deg": s["dynamic_angle"], "gdot_dem": s["layer_shear_rate"], "gdot_dem_se": s["layer_shear_rate_se"] if s["layer_shear_rate_se"] is not None else float("nan"),
               "delta_dem_m": s["layer_thickness"], "dem_cpu_s": ref["provenance"]["cpu_time_s"]}
        for ex in EXCHANGES + ["given-angle", "savage-kD", None]:
            j = run_continuum(exe, pid, ex)
            k = {"thin-layer": "thin", "mass-consistent": "mc", "balanced-depth": "bd", "given-angle": "ga", "savage-kD": "sav", None: "def"}[ex]
            if j is None:
                for f in ("IS", "d", "z", "dn", "cpu", "Pe"):
                    row[f"{f}_{k}" + ("_s" if f == "cpu" else "")] = float("nan")
                continue
            if ex is None:
                row["exchange_def"] = j["regime"]["layer_exchange"]
            row[f"IS_{k}"] = j["IS_steady"]
            row[f"d_{k}"] = j["IS_steady"] - IS
            row[f"z_{k}"] = (j["IS_steady"] - IS) / se
            row[f"dn_{k}"] = j["IS_steady_normalized"] - st["IS_normalized"]
            row[f"cpu_{k}_s"] = j["cpu_s"]
            row[f"Pe_{k}"] = j["regime"]["Peclet"]
            if ex == "savage-kD":
                continue
            if ex == "given-angle":
                row["gdot_given_angle"] = j["regime"]["shear_rate_mid_1_per_s"]
                continue
            row["gdot_model"] = j["regime"]["shear_rate_mid_1_per_s"]
            row["delta0_model_m"] = j["regime"]["delta0_m"]
            row["theta_model_deg"] = j["regime"].get("dynamic_angle_deg", float("nan"))
        rows.append(row)
        print(pid, "DEM %.4f +- %.4f  thin %.4f (%+.4f)  mc %.4f (%+.4f)  bd %.4f (%+.4f)  default (%s) %.4f (%+.4f)  given angle %.4f (%+.4f)  Savage k_D %.4f (%+.4f)" % (
            IS, se, row["IS_thin"], row["d_thin"], row["IS_mc"], row["d_mc"], row["IS_bd"], row["d_bd"], row["exchange_def"], row["IS_def"],
            row["d_def"], row["IS_ga"], row["d_ga"], row["IS_sav"], row["d_sav"]), flush=True)
    if not rows:
        raise SystemExit("no DEM references yet")
    with open(os.path.join(HERE, "results.csv"), "w") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0].keys()), lineterminator="\n")
        w.writeheader()
        for r in rows:
            w.writerow({k: (f"{v:.6g}" if isinstance(v, float) else v) for k, v in r.items()})
    write_md(rows)
    plot(rows)


def write_md(rows):
    lines = ["DEM IS = mean over seeds (references.py: SE from the pooled seed-to-seed spread); seed 1 ± its within-run SE beside.", "",
             "| point | mixture | RPM | Fr | fill | DEM IS ± SE (seeds: runs) | DEM seed 1 ± SE (window, rev) | DEM drift /rev | plateau | DEM MSER plateau (window, rev) | DEM IS noise-free | continuum thin-layer | Δ | Δ/SE | ΔISn | continuum mass-consistent | Δ | Δ/SE | continuum balanced-depth | Δ | Δ/SE | **default (mu-of-I angle, DEM-MSD k_D, default exchange): IS, Δ, Δ/SE** | given angle: IS, Δ | Savage k_D 0.042: IS, Δ | DEM CPU s | continuum CPU s (thin, mc, bd) | θ DEM / model | γ̇ DEM / model / given-angle (1/s) | δ DEM / δ0 model (mm) |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        lines.append(
            f"| {r['id']}{' (cal.)' if r['role'] == 'calibration' else ''} | {r['mixture']} | {r['rpm']:g} | {r['Fr']:.1e} | {r['fill']:.3f} | "
            f"{r['IS_dem']:.4f} ± {r['IS_dem_se']:.4f} ({r['seeds']}: {r['IS_dem_seed_runs']}) | "
            f"{r['IS_dem_seed1']:.4f} ± {r['IS_dem_seed1_se']:.4f} ({r['window_rev']}) | {r['IS_dem_drift_per_rev']:+.4f} ± {r['IS_dem_drift_se']:.4f} | "
            f"{'yes' if r['plateau'] else 'no'} | "
            f"{r['IS_dem_mser']:.4f} ± {r['IS_dem_mser_se']:.4f} ({r['mser_window_rev']}) | "
            f"{r['IS_dem_noise_free']:.4f} | {r['IS_thin']:.4f} | {r['d_thin']:+.4f} | {r['z_thin']:+.1f} | {r['dn_thin']:+.4f} | "
            f"{r['IS_mc']:.4f} | {r['d_mc']:+.4f} | {r['z_mc']:+.1f} | {r['IS_bd']:.4f} | {r['d_bd']:+.4f} | {r['z_bd']:+.1f} | {r['exchange_def']}: {r['IS_def']:.4f}, {r['d_def']:+.4f}, {r['z_def']:+.1f} | "
            f"{r['IS_ga']:.4f}, {r['d_ga']:+.4f} | {r['IS_sav']:.4f}, {r['d_sav']:+.4f} | "
            f"{r['dem_cpu_s']:.0f} | {r['cpu_thin_s']:.2f}, {r['cpu_mc_s']:.2f}, {r['cpu_bd_s']:.2f} | "
            f"{r['theta_dem_deg']:.1f} / {r['theta_model_deg']:.1f} | {r['gdot_dem']:.1f} ± {r['gdot_dem_se']:.1f} / {r['gdot_model']:.1f} / {r['gdot_given_angle']:.1f} | "
            f"{1e3 * r['delta_dem_m']:.1f} / {1e3 * r['delta0_model_m']:.1f} |")
    for k, name in (("thin", "thin-layer (mu-of-I angle)"), ("mc", "mass-consistent where possible (mu-of-I angle)"),
                    ("bd", "balanced-depth (mu-of-I angle)"),
                    ("def", "**default: mu-of-I angle, DEM-MSD k_D, default exchange**"),
                    ("ga", "given angle (session 5 kinematics), DEM-MSD k_D"), ("sav", "mu-of-I angle, Savage k_D = 0.042")):
        d = [abs(r[f"d_{k}"]) for r in rows if math.isfinite(r[f"d_{k}"])]
        lines.append("")
        lines.append(f"{name}: mean |Δ| = {sum(d) / len(d):.4f}, max |Δ| = {max(d):.4f}, "
                     f"{sum(1 for v in d if v <= 0.02)}/{len(d)} points within 0.02")
    with open(os.path.join(HERE, "results.md"), "w") as f:
        f.write("\n".join(lines) + "\n")


def plot(rows):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(6, 6), dpi=120)
    x = [r["IS_dem"] for r in rows]
    e = [2 * r["IS_dem_se"] for r in rows]
    ax.errorbar(x, [r["IS_thin"] for r in rows], xerr=e, fmt="o", label="thin-layer exchange", capsize=3)
    ax.errorbar(x, [r["IS_mc"] for r in rows], xerr=e, fmt="s", mfc="none", label="mass-consistent exchange (where possible)", capsize=3)
    ax.errorbar(x, [r["IS_bd"] for r in rows], xerr=e, fmt="^", mfc="none", label="balanced-depth exchange", capsize=3)
    for r in rows:
        ax.annotate(r["id"], (r["IS_dem"], r["IS_thin"]), fontsize=6, xytext=(3, 3), textcoords="offset points")
    lo, hi = 0.0, 0.5
    ax.plot([lo, hi], [lo, hi], "k-", lw=0.8, label="y = x")
    ax.fill_between([lo, hi], [lo - 0.02, hi - 0.02], [lo + 0.02, hi + 0.02], color="0.9", label="±0.02 (target)")
    ax.set_xlim(lo, hi)
    ax.set_ylim(lo, hi)
    ax.set_xlabel("DEM steady IS (error bars 2 SE)")
    ax.set_ylabel("continuum steady IS (predicted)")
    ax.set_title("segflow regression matrix: continuum vs DEM")
    ax.legend(fontsize=8, loc="upper left")
    fig.tight_layout()
    fig.savefig(os.path.join(HERE, "matrix.png"))


if __name__ == "__main__":
    main()
