#!/usr/bin/env python3
"""Continuum baffled drum vs the DEM's period-mean IS at every DEM point (issue 13 §2).

Reads validation/baffle/<run>.json (DEM) and validation/baffle/continuum/<run>.json (continuum,
run_continuum.sh); writes compare.md and compare.csv next to this script. Target: |continuum -
DEM period mean| <= 0.03 at every point, and the same trend with RPM.
"""
import csv
import glob
import json
import os
import re
import tomllib

here = os.path.dirname(os.path.abspath(__file__))
dem_dir = os.path.dirname(here)

def run_key(run):
    mix, rpm = run.rsplit("_rpm", 1)
    return (mix, float(rpm))


runs = sorted((os.path.basename(p)[:-5] for p in glob.glob(os.path.join(dem_dir, "*_rpm[0-9]*.json"))), key=run_key)


def dem_from_rev3(d):
    """Period-mean IS over revolutions 4 on (t >= 3 T), as validation/baffle/summarise.sh."""
    t = tomllib.loads(d["case_resolved_toml"])
    if t["tumbler"]["layer_from_revolution"] >= 3:
        return d["phase"]["IS_period_mean"], "phase_average"
    late = d["IS_per_revolution"][3:]
    return sum(late) / len(late), "revolution_means"


def main():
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
        dem_ref, dem_src = dem_from_rev3(d)
        t = tomllib.loads(d["case_resolved_toml"])
        npath = os.path.join(here, run + "_nobaffle.json")  # BAFFLE=0 run_continuum.sh: the same drum without its baffle
        nob = json.load(open(npath))["IS_steady"] if os.path.exists(npath) else float("nan")
        rows.append({
            "run": run, "mixture": run_key(run)[0], "rpm": rpm,
            "rho_l_over_rho_h": min(t["material"]["rho"], t["species2"]["rho"]) / max(t["material"]["rho"], t["species2"]["rho"]),
            "d_ratio": min(t["species2"]["d_ratio"], 1 / t["species2"]["d_ratio"]),
            "dem_IS_from_rev3": dem_ref, "dem_IS_source": dem_src,
            "dem_period_mean": dp["IS_period_mean"], "dem_min": dp["IS_period_min"], "dem_max": dp["IS_period_max"],
            "dem_mser": d["IS_steady"], "dem_mser_se": d["IS_steady_se"], "dem_last2_rev": sum(late) / len(late),
            "dem_random": d["IS_random_mixing"],
            # The DEM's IS carries the finite-particle noise of its boxes (its random-mixing IS); for
            # independent box noise E[IS^2] ~ IS_true^2 + IS_random^2, so this is the noise-free estimate.
            "dem_noise_free": max(0.0, dem_ref ** 2 - d["IS_random_mixing"] ** 2) ** 0.5,
            "cont_period_mean": p["IS_period_mean"], "cont_min": p["IS_period_min"], "cont_max": p["IS_period_max"],
            "cont_phase_bins_mean": p["IS_phase_bins_mean"],
            "delta": p["IS_period_mean"] - dem_ref,
            # The continuum field as the DEM's boxes would measure it (the same finite-particle noise added in
            # quadrature): sqrt(IS_c^2 + IS_random^2) - DEM. Beside, not instead of, the raw difference.
            "delta_noise_matched": (p["IS_period_mean"] ** 2 + d["IS_random_mixing"] ** 2) ** 0.5 - dem_ref,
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
        f.write("DEM reference: the period-mean IS from revolution 3 on (t >= 3 T; `IS_from_rev3`, validation/baffle/summarise.sh); "
                "the DEM's phase-bin range [min, max] is over its phase-averaged revolutions.\n\n")
        f.write("| run | rho_l/rho_h | d_s/d_l | RPM | DEM IS from rev 3 (source) | DEM phase range | DEM MSER +- SE | continuum IS_period_mean [min, max] "
                "| continuum - DEM | within 0.03 | noise-matched continuum - DEM | DEM random mixing / noise-free | continuum unbaffled | baffle effect | revolutions (to IS 1 %) "
                "| last change | CVODE steps / rhs evals | wall s | mass error | c range | full cut / in layer (share of T) | Pe |\n")
        f.write("|" + "---|" * 22 + "\n")
        for r in rows:
            f.write("| %s | %.3g | %.3g | %g | %s (%s) | [%s, %s] | %s +- %s | %s [%s, %s] | %+.3f | %s | %+.3f | %.3f / %.3f | %.3f | %+.3f | %d%s (%d) | %.1e | %d / %d | %.1f | %.1e | [%.2g, %.4g] | %.3f / %.3f | %.3g |\n" % (
                r["run"], r["rho_l_over_rho_h"], r["d_ratio"], r["rpm"], f3(r["dem_IS_from_rev3"]),
                "phase avg" if r["dem_IS_source"] == "phase_average" else "rev. means", f3(r["dem_min"]), f3(r["dem_max"]),
                f3(r["dem_mser"]), f3(r["dem_mser_se"]), f3(r["cont_period_mean"]), f3(r["cont_min"]), f3(r["cont_max"]),
                r["delta"], "yes" if abs(r["delta"]) <= 0.03 else "**no**", r["delta_noise_matched"], r["dem_random"], r["dem_noise_free"],
                r["cont_unbaffled_steady"], r["baffle_effect"], r["periods"], "" if r["converged"] else " (not converged)",
                r["periods_to_IS"], r["change_last"], r["steps"], r["rhs_evals"], r["wall_s"], r["mass_error"], r["c_min"],
                r["c_max"], r["full_cut_fraction"] or 0.0, r["in_layer_fraction"] or 0.0, r["Pe"]))
        f.write("\n")
        n_ok = sum(abs(r["delta"]) <= 0.03 for r in rows)
        f.write("- within 0.03 of the DEM at %d of %d points; max |continuum - DEM| = %.3f\n" % (
            n_ok, len(rows), max(abs(r["delta"]) for r in rows)))
        for mix in sorted({r["mixture"] for r in rows}):
            sel = [r for r in rows if r["mixture"] == mix]
            if len(sel) < 2:
                continue
            dd = sel[-1]["dem_IS_from_rev3"] - sel[0]["dem_IS_from_rev3"]
            cc = sel[-1]["cont_period_mean"] - sel[0]["cont_period_mean"]
            se = (sel[-1]["dem_mser_se"] ** 2 + sel[0]["dem_mser_se"] ** 2) ** 0.5
            f.write("- %s, %g -> %g RPM: DEM %+.3f (+- %.3f), continuum %+.3f (%s sign); max |continuum - DEM| = %.3f\n" % (
                mix, sel[0]["rpm"], sel[-1]["rpm"], dd, se, cc, "same" if dd * cc > 0 else "**opposite**",
                max(abs(r["delta"]) for r in sel)))
    print(open(os.path.join(here, "compare.md")).read())


if __name__ == "__main__":
    main()
