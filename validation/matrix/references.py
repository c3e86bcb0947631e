#!/usr/bin/python3
"""The matrix's multi-seed DEM references (issue 12, session 8): every point's steady IS as the mean
over its realisations, with an SE that includes the seed-to-seed spread.

A realisation is one DEM run of the point from the mixed start with its own seed: dem/<id> (seed 1)
and dem_seed<N>/<id> (seed N, validation/matrix/seed_queue.sh), each with its late-window
<id>.steady.json (late_window.py). Only runs at the reference's own step (points.csv dt) are
averaged; the dem_dt0* reruns (another step) are not.

Why a pooled spread: one run's SE (autocorrelation within its late window) does not see the slow
wander between realisations, which is 3-5x larger (NOTES.md, "DEM reference checks"). With 2-3
seeds a point's own sample SD has 1-2 degrees of freedom, so the realisation variance s_R^2 is
pooled over every group of same-point, same-step runs (sum of squared deviations from each group's
mean over sum of (n_i - 1); the dem_dt0 seed pair counts as a group). A point with n realisations
gets SE = sqrt(max(s_R^2, mean within-run SE^2) / n); the realisations are weighted equally (their
within-run SEs understate the spread, so inverse-variance weights would be spurious).
Writes dem/<id>.multi.json for every point with a reference and prints the table.
Usage: references.py
"""
import csv
import glob
import json
import math
import os

HERE = os.path.dirname(os.path.abspath(__file__))


def realisations(pid, dt, folders):
    out = []
    for folder in folders:
        sp = os.path.join(HERE, folder, pid + ".steady.json")
        rp = os.path.join(HERE, folder, pid + ".json")
        if not (os.path.exists(sp) and os.path.exists(rp)):
            continue
        ref, st = json.load(open(rp)), json.load(open(sp))
        run_dt = ref["dem_case"]["dem"]["dt"]
        if dt is not None and abs(run_dt - dt) > 1e-12:
            continue
        out.append({"folder": folder, "seed": ref["dem_case"]["tumbler"]["seed"], "dt": run_dt,
                    "revolutions": ref["dem_summary"]["revolutions"], "window_revolutions": st["window_revolutions"],
                    "IS": st["IS"], "IS_se": st["IS_se"], "cpu_time_s": ref["provenance"]["cpu_time_s"]})
    return out


def seed_folders(prefix):
    return [prefix] + sorted(os.path.basename(p) for p in glob.glob(os.path.join(HERE, prefix + "_seed*")))


def pooled(groups):
    ss, dof = 0.0, 0
    for g in groups:
        if len(g) < 2:
            continue
        m = sum(r["IS"] for r in g) / len(g)
        ss += sum((r["IS"] - m) ** 2 for r in g)
        dof += len(g) - 1
    return (math.sqrt(ss / dof) if dof else float("nan")), dof


def main():
    points = list(csv.DictReader(open(os.path.join(HERE, "points.csv"))))
    main_groups, all_groups = {}, []
    for p in points:
        if not os.path.exists(os.path.join(HERE, "dem", p["id"] + ".json")):
            continue
        ref_dt = json.load(open(os.path.join(HERE, "dem", p["id"] + ".json")))["dem_case"]["dem"]["dt"]
        main_groups[p["id"]] = realisations(p["id"], ref_dt, seed_folders("dem"))
        all_groups.append(main_groups[p["id"]])
        all_groups.append(realisations(p["id"], None, seed_folders("dem_dt0")))
    s_R, dof = pooled(all_groups)
    print(f"pooled realisation SD s_R = {s_R:.4f} ({dof} degrees of freedom)")
    for pid, g in main_groups.items():
        n = len(g)
        mean = sum(r["IS"] for r in g) / n
        within = sum(r["IS_se"] ** 2 for r in g) / n
        own = math.sqrt(sum((r["IS"] - mean) ** 2 for r in g) / (n - 1)) if n > 1 else float("nan")
        se = math.sqrt(max(s_R ** 2, within) / n)
        out = {"what": "multi-seed DEM steady IS of the matrix point: equal-weight mean of its realisations at the "
                       "reference's step; SE = sqrt(max(s_R^2, mean within-run SE^2) / n), s_R pooled over all points "
                       "(validation/matrix/references.py)",
               "IS": mean, "IS_se": se, "realisations": n, "own_sd": own if n > 1 else None,
               "pooled_sd": s_R, "pooled_dof": dof, "runs": g}
        with open(os.path.join(HERE, "dem", pid + ".multi.json"), "w") as f:
            json.dump(out, f, indent=1)
            f.write("\n")
        seeds = ",".join(str(r["seed"]) for r in g)
        print(f"{pid:14} n={n} (seeds {seeds}) IS {mean:.4f} +- {se:.4f}  runs " +
              " ".join(f"{r['IS']:.4f}" for r in g) + (f"  own SD {own:.4f}" if n > 1 else ""))


if __name__ == "__main__":
    main()
