#!/usr/bin/env python3
"""The layer-storage model's kinematics against the DEM's phase averages (issue 13 §2, before any
segregation): for every DEM run of validation/baffle it runs `segflow --case tumbler_baffle` with
the run's RPM, fill, dynamic angle and measured layer shear rate, output.layer_storage = true and
geometry.baffle_thickness = the DEM baffle's particle diameter, keeps the model's block
(storage/<run>.json) and compares, per phase bin of the baffle angle:
  - the layer flux over the middle of the chord (|x| < L/2) over its period mean (cut_flux.py's
    DEM measure): the quasi-steady model holds it at 1;
  - the tilt of the surface (the DEM's per-phase fitted angle less its period mean; the model's
    least-squares line through its surface);
  - the layer depth at the centre over its period mean;
  - the detrended surface profile (DEM: the surface relative to its fitted chord);
  - where the plate obstructs the layer (model) and where the DEM finds the baffle inside its layer.
The DEM's own noise on a phase bin is estimated from the bins in which neither finds the plate in
the layer (there both should read 1 / 0), so a difference can be judged against it.
Tilt is compared twice: as before (session 8) the DEM's fitted angle against the least-squares line
through the model's whole surface, and in the DEM's own measure (the model's phase.measured_angle_deg:
the DEM scene's column fit over |x_lab| < 0.6 L applied to the model, the plate's solid counted out),
beside the steady surface read the same way ('flat + plate'); the DEM's tilt noise is the RMS of its angle
less 'flat + plate' in the quiet bins.
Usage (repository root): validation/baffle/continuum/storage_check.py BUILD_DIR [RUN ...] [--set KEY=VALUE ...] [--tag TAG] [--reuse]
(--reuse: compare the stored storage/<run>[_TAG].json without running segflow.) Writes validation/baffle/continuum/storage_check[_TAG].md (and storage/<run>[_TAG].json); a --set after the
defaults overrides them (e.g. --set geometry.baffle_thickness=0 --tag thin)."""
import json
import math
import os
import subprocess
import sys
import tempfile
import tomllib

here = os.path.dirname(os.path.abspath(__file__))
dem_dir = os.path.dirname(here)
store = os.path.join(here, "storage")
DEFAULT_RUNS = ["density_rpm4", "density_rpm8", "density_rpm16", "density_rpm32", "dens016_rpm16", "dens080_rpm32",
                "size_rpm8", "size075long_rpm16", "size_rpm32", "size060_rpm16", "size090_rpm32"]


def conditions(run):
    j = json.load(open(os.path.join(dem_dir, run + ".json")))
    t = tomllib.loads(j["case_resolved_toml"])
    return j, t["tumbler"]["rpm"], j["fill"], j["dynamic_angle"], j["layer_shear_rate"], t["particle"]["d"]


def run_model(seg, run, extra, tag):
    j, rpm, fill, theta, gdot, d = conditions(run)
    with tempfile.TemporaryDirectory() as tmp:
        cmd = ["nice", "-n", "10", seg, "--case", "tumbler_baffle", "--quiet", "--json", "--no-plots",
               "--set", "flow.rpm=%r" % rpm, "--set", "geometry.fill=%r" % fill, "--set", "flow.dynamic_angle=%r" % theta,
               "--set", "flow.shear_rate=%r" % gdot, "--set", "geometry.baffle_thickness=%r" % d,
               "--set", "output.layer_storage=true", "--set", "numerics.cells_across=6",
               "--set", "numerics.t_end=%r" % (60.0 / rpm), "--out", os.path.join(tmp, "o.h5")] + extra
        out = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
    m = json.loads(out)["periodic"]["layer_storage"]
    m["conditions"] = {"rpm": rpm, "fill": fill, "dynamic_angle_deg": theta, "shear_rate": gdot, "baffle_thickness_m": d,
                       "extra": extra}
    os.makedirs(store, exist_ok=True)
    json.dump(m, open(os.path.join(store, run + tag + ".json"), "w"), indent=1)
    return j, m


def mid_flux(xi, rows):
    half = max(abs(x) for x in xi) / 2
    mids = []
    for q in rows:
        v = [f for x, f in zip(xi, q) if abs(x) < half and f is not None]
        mids.append(sum(v) / len(v) if v else float("nan"))
    mean = sum(m for m in mids if not math.isnan(m)) / sum(not math.isnan(m) for m in mids)
    return [m / mean for m in mids]


def interp(xs, ys, x):
    if x <= xs[0]:
        return ys[0]
    for i in range(1, len(xs)):
        if x <= xs[i]:
            a = (x - xs[i - 1]) / (xs[i] - xs[i - 1])
            return ys[i - 1] + a * (ys[i] - ys[i - 1])
    return ys[-1]


def rms(v):
    v = [x for x in v if x is not None and not math.isnan(x)]
    return math.sqrt(sum(x * x for x in v) / len(v)) if v else float("nan")


def corr(a, b):
    n = len(a)
    ma, mb = sum(a) / n, sum(b) / n
    sa = math.sqrt(sum((x - ma) ** 2 for x in a))
    sb = math.sqrt(sum((x - mb) ** 2 for x in b))
    return sum((x - ma) * (y - mb) for x, y in zip(a, b)) / (sa * sb) if sa > 0 and sb > 0 else float("nan")


def compare(run, dem, m):
    ph = dem["phase"]
    xi = ph["profiles"]["xi"]
    B = len(ph["dynamic_angle"])
    dq = mid_flux(xi, ph["profiles"]["layer_flux"])
    mq = m["phase"]["mid_chord_flux_ratio"]
    dem_tilt = [a - sum(ph["dynamic_angle"]) / B for a in ph["dynamic_angle"]]
    mt = m["phase"]["tilt_deg"]
    mtilt = [t - sum(mt) / B for t in mt]
    # The surface angle as the DEM scene measures it (particle volume in laboratory columns over
    # |x_lab| < 0.6 L, the plate's solid not counted; the model's measured_angle): the storage model's,
    # and the steady surface's with the plate where it is (what the quasi-steady layer reads).
    ma = m["phase"].get("measured_angle_deg")
    fa = m["phase"].get("measured_angle_steady_surface_deg")
    mmeas = [a - sum(ma) / B for a in ma] if ma else [float("nan")] * B
    fmeas = [a - sum(fa) / B for a in fa] if fa else [float("nan")] * B
    # Layer depth at the centre over its period mean.
    dh = ph["layer_thickness_centre"]
    dh = [h / (sum(dh) / B) for h in dh]
    x = m["x_m"]
    mh = [interp(x, row, ph["centre_xi"]) for row in m["phase"]["depth_m"]]
    mh = [h / (sum(mh) / B) for h in mh]
    # Surface profiles on the DEM's columns (both detrended).
    srf = []
    for b in range(B):
        for k, xk in enumerate(xi):
            s = ph["profiles"]["surface"][b][k]
            if s is None or abs(xk) >= max(x):
                continue
            srf.append((s, interp(x, m["phase"]["surface_detrended_m"][b], xk)))
    dem_in = [c["depth_fraction"] > 0 for c in ph["cut"]]
    mod_in = [p is not None for p in m["phase"]["plate_x_m"]]
    quiet = [b for b in range(B) if not dem_in[b] and not mod_in[b]]
    noise = rms([dq[b] - 1 for b in quiet])
    # The same for the tilt in the DEM's measure: the DEM's angle less the steady surface's read with the plate,
    # in those bins (the plate's solid may still sit in the window's columns there, below the layer).
    tilt_noise = rms([dem_tilt[b] - fmeas[b] for b in quiet])
    return {"run": run, "B": B, "dq": dq, "mq": mq, "dem_tilt": dem_tilt, "mtilt": mtilt, "dh": dh, "mh": mh,
            "noise": noise, "tilt_noise": tilt_noise, "quiet": len(quiet),
            "rms_qs": rms([v - 1 for v in dq]), "rms_storage": rms([a - b for a, b in zip(dq, mq)]),
            "corr_q": corr(dq, mq), "rms_tilt_qs": rms(dem_tilt), "rms_tilt": rms([a - b for a, b in zip(dem_tilt, mtilt)]),
            "corr_tilt": corr(dem_tilt, mtilt), "mmeas": mmeas, "fmeas": fmeas,
            "rms_meas_flat": rms([a - b for a, b in zip(dem_tilt, fmeas)]), "corr_meas_flat": corr(dem_tilt, fmeas),
            "rms_meas": rms([a - b for a, b in zip(dem_tilt, mmeas)]), "corr_meas": corr(dem_tilt, mmeas),
            "cut_both": sum(a and b for a, b in zip(dem_in, mod_in)), "cut_dem": sum(a and not b for a, b in zip(dem_in, mod_in)),
            "cut_model": sum(b and not a for a, b in zip(dem_in, mod_in)), "rms_h_qs": rms([v - 1 for v in dh]),
            "rms_h": rms([a - b for a, b in zip(dh, mh)]), "srf_dem": rms([s for s, _ in srf]),
            "srf_diff": rms([s - t for s, t in srf]), "dem_in": dem_in, "mod_in": mod_in, "m": m}


def main():
    args = sys.argv[1:]
    if not args:
        sys.exit(__doc__)
    seg = os.path.realpath(os.path.join(args[0], "segflow"))
    extra, runs, k, tag, reuse = [], [], 1, "", False
    while k < len(args):
        if args[k] == "--reuse":
            reuse = True
            k += 1
        elif args[k] == "--tag":
            tag = "_" + args[k + 1]
            k += 2
        elif args[k] == "--set":
            extra += ["--set", args[k + 1]]
            k += 2
        else:
            runs.append(args[k])
            k += 1
    named = "".join(" " + r for r in runs)
    runs = runs or DEFAULT_RUNS
    res = []
    for run in runs:
        if reuse:
            dem, m = json.load(open(os.path.join(dem_dir, run + ".json"))), json.load(open(os.path.join(store, run + tag + ".json")))
        else:
            dem, m = run_model(seg, run, extra, tag)
        res.append(compare(run, dem, m))
    out = ["# The layer-storage model against the DEM's phase averages", "",
           "`validation/baffle/continuum/storage_check.py build%s` (model: src/continuum/baffle_layer_storage.*, "
           "validation/baffle/STORAGE.md; DEM: validation/baffle/<run>.json). Per run, over the phase bins: RMS of "
           "DEM - model for the quasi-steady layer (qs: flux ratio 1, tilt 0, depth ratio 1) and the storage model, "
           "their correlation, and the DEM's noise (RMS of its flux ratio - 1 in the bins where neither has the plate "
           "in the layer)." % (named + "".join(" --set " + e for e in extra[1::2]) + (" --tag " + tag[1:] if tag else "")), "",
           "| run | full-cut share of the period (model) | volume error | periods | flux ratio: DEM noise | RMS qs | RMS storage | corr | "
           "tilt deg (model's chord fit): RMS qs | RMS storage | corr | tilt deg (DEM measure): RMS flat + plate | corr | RMS storage | corr | "
           "centre depth ratio: RMS qs | RMS storage | surface mm: DEM RMS | RMS DEM - model | "
           "bins with the plate in the layer: both / DEM only / model only |",
           "|" + "---|" * 20]
    for r in res:
        m = r["m"]
        out.append("| %s | %.3f | %.1e | %d | %.2f | %.2f | %.2f | %.2f | %.1f | %.1f | %.2f | %.1f | %.2f | %.1f | %.2f | %.2f | %.2f | %.2f | %.2f | %d / %d / %d |" % (
            r["run"], m["full_cut_fraction_of_period"], m["volume_error_max_relative"], m["periods"], r["noise"],
            r["rms_qs"], r["rms_storage"], r["corr_q"], r["rms_tilt_qs"], r["rms_tilt"], r["corr_tilt"],
            r["rms_meas_flat"], r["corr_meas_flat"], r["rms_meas"], r["corr_meas"], r["rms_h_qs"],
            r["rms_h"], r["srf_dem"] * 1e3, r["srf_diff"] * 1e3, r["cut_both"], r["cut_dem"], r["cut_model"]))
    out += ["", "Per phase bin (DEM / storage model): mid-chord flux ratio, tilt (deg), plate in the layer (D: DEM's cut, M: "
            "model's obstruction, F: model full cut > half the bin).", ""]
    for r in res:
        out.append("**%s**" % r["run"])
        out.append("")
        out.append("| bin | " + " | ".join(str(b) for b in range(r["B"])) + " |")
        out.append("|" + "---|" * (r["B"] + 1))
        out.append("| flux DEM | " + " | ".join("%.2f" % v for v in r["dq"]) + " |")
        out.append("| flux model | " + " | ".join("%.2f" % v for v in r["mq"]) + " |")
        out.append("| tilt DEM | " + " | ".join("%.1f" % v for v in r["dem_tilt"]) + " |")
        out.append("| tilt model | " + " | ".join("%.1f" % v for v in r["mtilt"]) + " |")
        full = r["m"]["phase"]["full_cut_fraction"]
        out.append("| plate | " + " | ".join(("D" if d else "") + ("M" if mm else "") + ("F" if f > 0.5 else "")
                                          for d, mm, f in zip(r["dem_in"], r["mod_in"], full)) + " |")
        out.append("")
    # Per family (density: fill ~0.51; size: fill 0.32-0.35), the range over its runs.
    fam = {"density": [r for r in res if r["run"].startswith("dens")], "size": [r for r in res if r["run"].startswith("size")]}
    keys = [("noise", "flux ratio: DEM noise"), ("rms_qs", "flux RMS qs"), ("rms_storage", "flux RMS storage"),
            ("corr_q", "flux corr"), ("tilt_noise", "tilt: DEM noise"), ("rms_tilt_qs", "tilt RMS flat"), ("rms_meas_flat", "tilt RMS flat + plate solid"),
            ("corr_meas_flat", "tilt corr flat + plate"), ("rms_meas", "tilt RMS storage"), ("corr_meas", "tilt corr storage"),
            ("rms_h_qs", "centre depth RMS qs"), ("rms_h", "centre depth RMS storage")]
    summ = ["", "Per family, range over its runs (tilt in the DEM's measure: its fitted surface angle less its period mean, "
            "against the model's measured_angle, the DEM scene's column fit applied to the model's surface with the plate's "
            "solid counted out; 'flat + plate solid' is the steady surface read the same way):", "",
            "| family | runs | " + " | ".join(k[1] for k in keys) + " |", "|" + "---|" * (len(keys) + 2)]
    for name, rs in fam.items():
        if not rs:
            continue
        cells = []
        for k, _ in keys:
            v = [r[k] for r in rs if not math.isnan(r[k])]
            cells.append("%.2f..%.2f" % (min(v), max(v)) if v else "-")
        summ.append("| %s | %d | " % (name, len(rs)) + " | ".join(cells) + " |")
    loads = ["", "Plate load (last period): " + ", ".join("%s %.0f mm^2 lifted (max on the plate %.0f)" % (
        r["run"], 1e6 * r["m"].get("load_captured_m2_last_period", 0.0), 1e6 * r["m"].get("load_max_m2", 0.0)) for r in res) + "."]
    out[4:4] = summ + loads + [""]
    # Tilt rows in the DEM's measure, per run.
    extra_rows = {}
    for r in res:
        extra_rows[r["run"]] = ["| tilt model, DEM measure | " + " | ".join("%.1f" % v for v in r["mmeas"]) + " |",
                                "| tilt flat + plate solid | " + " | ".join("%.1f" % v for v in r["fmeas"]) + " |"]
    final = []
    current = None
    for line in out:
        if line.startswith("**") and line.endswith("**"):
            current = line.strip("*")
        final.append(line)
        if current in extra_rows and line.startswith("| tilt model |"):
            final += extra_rows[current]
    out = final
    json.dump([{k: v for k, v in r.items() if k != "m"} for r in res], open(os.path.join(here, "storage_check%s.json" % tag), "w"), indent=1)
    open(os.path.join(here, "storage_check%s.md" % tag), "w").write("\n".join(out) + "\n")
    print("\n".join(out))


if __name__ == "__main__":
    main()
