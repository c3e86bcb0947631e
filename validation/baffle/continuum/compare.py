#!/usr/bin/env python3
"""Continuum baffled drum vs the DEM's period-mean IS at every DEM point (issue 13 §2).

Reads validation/baffle/<run>.json (DEM) and validation/baffle/continuum/<run>.json (continuum,
run_continuum.sh); writes compare.md and compare.csv next to this script. Target: |continuum -
DEM period mean| <= 0.03 at every point, and the same trend with RPM.
"""
import csv
import json
import os
import re

here = os.path.dirname(os.path.abspath(__file__))
dem_dir = os.path.dirname(here)
runs = ["density_rpm4", "density_rpm8", "density_rpm16", "density_rpm32", "size_rpm8", "size_rpm16", "size_rpm32"]
rows = []
for run in runs:
    cpath = os.path.join(here, run + ".json")
    if not os.path.exists(cpath):
        continue
    d = json.load(open(os.path.join(dem_dir, run + ".json")))
    c = json.load(open(cpath))
    p, dp = c["periodic"], d["phase"]
    rpm = float(re.search(r"\nrpm = ([-0-9.eE+]+)", d["case_resolved_toml"]).group(1))
    late = d["IS_per_revolution"][-2:]
    npath = os.path.join(here, run + "_nobaffle.json")  # BAFFLE=0 run_continuum.sh: the same drum without its baffle
    nob = json.load(open(npath))["IS_steady"] if os.path.exists(npath) else float("nan")
    rows.append({
        "run": run, "mixture": run.split("_")[0], "rpm": rpm,
        "dem_period_mean": dp["IS_period_mean"], "dem_min": dp["IS_period_min"], "dem_max": dp["IS_period_max"],
        "dem_mser": d["IS_steady"], "dem_mser_se": d["IS_steady_se"], "dem_last2_rev": sum(late) / len(late),
        "dem_random": d["IS_random_mixing"],
        # The DEM's IS carries the finite-particle noise of its boxes (its random-mixing IS); for
        # independent box noise E[IS^2] ~ IS_true^2 + IS_random^2, so this is the noise-free estimate.
        "dem_noise_free": max(0.0, dp["IS_period_mean"] ** 2 - d["IS_random_mixing"] ** 2) ** 0.5,
        "cont_period_mean": p["IS_period_mean"], "cont_min": p["IS_period_min"], "cont_max": p["IS_period_max"],
        "cont_phase_bins_mean": p["IS_phase_bins_mean"],
        "delta": p["IS_period_mean"] - dp["IS_period_mean"],
        "cont_unbaffled_steady": nob, "baffle_effect": p["IS_period_mean"] - nob,
        "periods": p["periods"], "converged": p["converged"], "periods_to_IS": p["periods_to_IS_within_1_percent"],
        "change_last": p["change_per_period"][-1],
        "steps": c["solver"]["steps"], "rhs_evals": c["solver"]["rhs_evals"] + c["solver"]["rhs_evals_jacobian"],
        "wall_s": c["wall_s"], "mass_error": c["mass_error"], "c_min": c["c_min"], "c_max": c["c_max"],
        "full_cut_fraction": c["regime"].get("baffle_full_cut_fraction_of_period"),
        "in_layer_fraction": c["regime"].get("baffle_in_layer_fraction_of_period"),
        "exchange": c["regime"].get("layer_exchange"), "Pe": c["regime"].get("Peclet"),
    })

with open(os.path.join(here, "compare.csv"), "w", newline="") as f:
    w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
    w.writeheader()
    w.writerows(rows)


def f3(x):
    return "%.3f" % x


with open(os.path.join(here, "compare.md"), "w") as f:
    f.write("| run | RPM | DEM period mean [min, max] | DEM MSER +- SE | DEM last 2 rev | continuum period mean [min, max] "
            "| continuum - DEM | within 0.03 | DEM random mixing / noise-free period mean | continuum unbaffled (steady) | baffle effect | revolutions (to IS 1 %) | last change | CVODE steps / rhs evals | wall s "
            "| mass error | c range | exchange | Pe |\n")
    f.write("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n")
    for r in rows:
        f.write("| %s | %g | %s [%s, %s] | %s +- %s | %s | %s [%s, %s] | %+.3f | %s | %.3f / %.3f | %.3f | %+.3f | %d%s (%d) | %.1e | %d / %d | %.1f | %.1e | [%.2g, %.4g] | %s | %.3g |\n" % (
            r["run"], r["rpm"], f3(r["dem_period_mean"]), f3(r["dem_min"]), f3(r["dem_max"]), f3(r["dem_mser"]),
            f3(r["dem_mser_se"]), f3(r["dem_last2_rev"]), f3(r["cont_period_mean"]), f3(r["cont_min"]), f3(r["cont_max"]),
            r["delta"], "yes" if abs(r["delta"]) <= 0.03 else "**no**", r["dem_random"], r["dem_noise_free"], r["cont_unbaffled_steady"], r["baffle_effect"], r["periods"], "" if r["converged"] else " (not converged)",
            r["periods_to_IS"], r["change_last"], r["steps"], r["rhs_evals"], r["wall_s"], r["mass_error"], r["c_min"],
            r["c_max"], r["exchange"], r["Pe"]))
    f.write("\n")
    for mix in ("density", "size"):
        sel = [r for r in rows if r["mixture"] == mix]
        if len(sel) < 2:
            continue
        dd = sel[-1]["dem_period_mean"] - sel[0]["dem_period_mean"]
        cc = sel[-1]["cont_period_mean"] - sel[0]["cont_period_mean"]
        f.write("- %s, %g -> %g RPM: DEM period mean %+.3f, continuum %+.3f (%s sign); max |continuum - DEM| = %.3f\n" % (
            mix, sel[0]["rpm"], sel[-1]["rpm"], dd, cc, "same" if dd * cc > 0 else "**opposite**",
            max(abs(r["delta"]) for r in sel)))
print(open(os.path.join(here, "compare.md")).read())
