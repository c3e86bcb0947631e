#!/usr/bin/env python3
"""Turn one `segflow dem --case tumbler_dem --json` run into validation/tumbler_dem/dem_reference.json.

Reads the JSON summary the run printed and its HDF5 series (through h5dump, no Python HDF5 module
needed), and adds what the scene does not report itself:
  * the standard error of the steady IS. The scene gives the MSER plateau mean and the standard
    deviation of the samples in it; the samples (40 per revolution) are strongly correlated, so
    sd / sqrt(n) would understate the error. Two estimates are made on the raw samples inside the
    scene's window and the larger is kept:
      - integrated autocorrelation time with Sokal's self-consistent window (M >= 5 tau_int),
        SE = sd sqrt(tau_int / n);
      - non-overlapping batch means, one revolution per batch, SE = sd(batch means) / sqrt(n_b).
  * the steady normalised IS: the mean of IS/sqrt(<C>(1-<C>)) over the same window, same SE rule;
  * the steady dynamic angle over the same window, same SE rule;
  * the linear drift of IS(t) inside the window and its SE (autocorrelation-inflated), to show
    that the window is a plateau;
  * provenance: exact command, git commit, UTC start/end, wall and CPU time.

Usage (see NOTES.md):
  make_reference.py --json dem.json --h5 run.h5 --command "..." --commit SHA --start ISO --end ISO \
                    --cpu-seconds S --out dem_reference.json
"""
import argparse
import json
import math
import os
import subprocess
import tempfile
import tomllib


def read_series(h5, name):
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "d.txt")
        subprocess.run(["h5dump", "-y", "-w", "0", "-o", path, "-d", name, h5], check=True,
                       stdout=subprocess.DEVNULL)
        with open(path) as f:
            text = f.read()
    return [float(v) for v in text.replace("\n", ",").split(",") if v.strip()]


def read_case(h5):
    """The resolved DEM case the run used (root attribute `case`, TOML) as a dict."""
    out = subprocess.run(["h5dump", "-a", "/case", h5], check=True, capture_output=True, text=True).stdout
    body = out[out.index('(0): "') + 6:out.rindex('"')]
    return tomllib.loads("\n".join(line.strip() for line in body.splitlines()))


def mean(x):
    return sum(x) / len(x)


def sd(x):
    m = mean(x)
    return math.sqrt(sum((v - m) ** 2 for v in x) / (len(x) - 1))


def tau_int(x):
    """Integrated autocorrelation time (in samples), Sokal's window M >= 5 tau."""
    n = len(x)
    m = mean(x)
    c0 = sum((v - m) ** 2 for v in x) / n
    if c0 == 0.0:
        return 1.0, 0
    tau = 1.0
    for k in range(1, n // 2):
        ck = sum((x[i] - m) * (x[i + k] - m) for i in range(n - k)) / n
        tau += 2.0 * ck / c0
        if k >= 5.0 * tau:
            return max(tau, 1.0), k
    return max(tau, 1.0), n // 2


def batch_se(x, per_batch):
    nb = len(x) // per_batch
    if nb < 2:
        return float("nan"), nb
    means = [mean(x[b * per_batch:(b + 1) * per_batch]) for b in range(nb)]
    return sd(means) / math.sqrt(nb), nb


def window_stats(t, x, t0, t1, per_rev):
    w = [v for tt, v in zip(t, x) if t0 - 1e-9 <= tt <= t1 + 1e-9]
    n = len(w)
    s = sd(w)
    tau, M = tau_int(w)
    se_ac = s * math.sqrt(tau / n)
    se_bm, nb = batch_se(w, per_rev)
    se = max(se_ac, se_bm) if math.isfinite(se_bm) else se_ac
    return {
        "mean": mean(w), "sd": s, "samples": n, "tau_int_samples": tau, "tau_window": M,
        "se_autocorrelation": se_ac, "se_batch_means": se_bm, "batches": nb, "se": se,
    }


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--json", required=True)
    ap.add_argument("--h5", required=True)
    ap.add_argument("--command", required=True)
    ap.add_argument("--commit", required=True)
    ap.add_argument("--start", required=True)
    ap.add_argument("--end", required=True)
    ap.add_argument("--cpu-seconds", type=float, required=True)
    ap.add_argument("--samples-per-revolution", type=int, default=40)
    ap.add_argument("--case-file", default="cases/tumbler_dem.toml")
    ap.add_argument("--out", required=True)
    a = ap.parse_args()

    with open(a.json) as f:
        dem = json.load(f)
    t = read_series(a.h5, "/tumbler/series/t")
    IS = read_series(a.h5, "/tumbler/series/IS")
    ISn = read_series(a.h5, "/tumbler/series/IS_normalized")
    ang = read_series(a.h5, "/tumbler/series/dynamic_angle")
    t0, t1 = dem["IS_steady_window"]
    T_rev = t[-1] / dem["revolutions"]
    st_is = window_stats(t, IS, t0, t1, a.samples_per_revolution)
    st_isn = window_stats(t, ISn, t0, t1, a.samples_per_revolution)
    st_ang = window_stats(t, ang, t0, t1, a.samples_per_revolution)
    # Drift inside the window: least-squares slope of IS(t), per revolution.
    w = [(tt, v) for tt, v in zip(t, IS) if t0 - 1e-9 <= tt <= t1 + 1e-9]
    tm = mean([p[0] for p in w])
    vm = mean([p[1] for p in w])
    sxx = sum((p[0] - tm) ** 2 for p in w)
    slope = sum((p[0] - tm) * (p[1] - vm) for p in w) / sxx
    # Its standard error, with the residual variance inflated by the autocorrelation time.
    res = [p[1] - vm - slope * (p[0] - tm) for p in w]
    s_res = math.sqrt(sum(r * r for r in res) / (len(res) - 2))
    slope_se = s_res * math.sqrt(tau_int(res)[0] / sxx)

    ref = {
        "what": "DEM reference for the continuum tumbler regression test "
                "(tests/regression/test_tumbler_dem_is.cpp); produced by validation/tumbler_dem/make_reference.py",
        "provenance": {
            "command": a.command,
            "case_file": a.case_file,
            "segflow_git_commit": a.commit,
            "started_utc": a.start,
            "finished_utc": a.end,
            "wall_time_s": dem.get("wall_time"),
            "cpu_time_s": a.cpu_seconds,
            "threads": 1,
        },
        "steady": {
            "method": "MSER plateau of IS(t) (continuum/intensity.hpp detect_plateau) as reported by the scene; "
                      "SE = max(autocorrelation-time SE, one-revolution batch-means SE) on the raw samples in the window",
            "window_s": [t0, t1],
            "window_revolutions": [t0 / T_rev, t1 / T_rev],
            "IS": dem["IS_steady"],
            "IS_sd": dem["IS_steady_sd"],
            "IS_se": st_is["se"],
            "IS_raw_window": st_is,
            "IS_drift_per_revolution": slope * T_rev,
            "IS_drift_se_per_revolution": slope_se * T_rev,
            "IS_normalized": st_isn["mean"],
            "IS_normalized_se": st_isn["se"],
            "IS_normalized_raw_window": st_isn,
            "dynamic_angle_deg": st_ang["mean"],
            "dynamic_angle_se_deg": st_ang["se"],
            "dynamic_angle_sd_deg": st_ang["sd"],
        },
        "dem_case": read_case(a.h5),
        "dem_summary": {k: v for k, v in dem.items() if k != "output"},
        "series": {
            "t_s": [round(v, 6) for v in t],
            "IS": [round(v, 6) for v in IS],
            "IS_normalized": [round(v, 6) for v in ISn],
            "dynamic_angle_deg": [round(v, 4) for v in ang],
        },
    }
    with open(a.out, "w") as f:
        json.dump(ref, f, indent=1)
        f.write("\n")
    s = ref["steady"]
    print(f"IS_steady {s['IS']:.5f} +- {s['IS_se']:.5f} (SE; sd {s['IS_sd']:.5f}, tau_int {st_is['tau_int_samples']:.1f} "
          f"samples, batches SE {st_is['se_batch_means']:.5f}), window {t0:.2f}-{t1:.2f} s, "
          f"normalised {s['IS_normalized']:.5f} +- {s['IS_normalized_se']:.5f}, angle {s['dynamic_angle_deg']:.2f} deg, "
          f"drift {s['IS_drift_per_revolution']:.5f} +- {s['IS_drift_se_per_revolution']:.5f}/rev")


if __name__ == "__main__":
    main()
