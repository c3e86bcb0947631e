#!/usr/bin/python3
"""Does the matrix DEM's dt = 5e-5 s move IS? One point rerun at the recommended step, compared with the
stored reference over the same revolutions (3-5; same seed and start, so the same settled bed).

  nice -n 10 env OMP_NUM_THREADS=1 build/segflow dem --case cases/matrix_dem.toml --json --threads 1 --quiet \\
      --set tumbler.rpm=17 --set tumbler.particles=572 --set tumbler.species2_fraction=0.5 --set species2.d_ratio=1.0 \\
      --set material.rho=1300 --set species2.rho=2500 --set tumbler.revolutions=5 --set dem.dt=0 \\
      --out /tmp/E_dtcheck/ag_r17_f50_dt0.h5
  /usr/bin/python3 validation/matrix/dt_check.py ag_r17_f50 /tmp/E_dtcheck/ag_r17_f50_dt0.h5   (needs h5dump)

Window statistics as late_window.py (SE = max(autocorrelation, half-revolution batch means)).
Writes dem/ID.dt_check.json.
"""
import json
import os
import re
import subprocess
import sys

from late_window import mr  # validation/tumbler_dem/make_reference.py

HERE = os.path.dirname(os.path.abspath(__file__))


def h5(path, dset):
    out = subprocess.run(["h5dump", "-d", dset, "-y", "-w", "0", path], capture_output=True, text=True, check=True).stdout
    body = out[out.index("DATA {") + 6:]
    return [float(x) for x in re.findall(r"[-+0-9.eE]+", body[:body.index("}")])]


def window(t, IS, revs, T, per_rev, lo=3.0, hi=5.0):
    return mr.window_stats(t, IS, lo * T, min(hi * T, t[-1]), per_rev // 2)


def main(pid, h5_path):
    ref = json.load(open(os.path.join(HERE, "dem", pid + ".json")))
    per_rev = ref["dem_case"]["tumbler"]["samples_per_revolution"]
    T = 60.0 / ref["dem_case"]["tumbler"]["rpm"]
    s = ref["series"]
    a = window(s["t_s"], s["IS"], 5, T, per_rev)
    t, IS = h5(h5_path, "/tumbler/series/t"), h5(h5_path, "/tumbler/series/IS")
    b = window(t, IS, 5, T, per_rev)
    d = b["mean"] - a["mean"]
    se = (a["se"] ** 2 + b["se"] ** 2) ** 0.5
    out = {"what": "IS over revolutions 3-5: stored reference (its dt) vs a rerun at the recommended step (dt_check.py)",
           "reference_dt": ref["dem_case"]["dem"]["dt"], "reference": a, "rerun": b, "difference": d, "difference_se": se}
    print(f"{pid}: revolutions 3-5 IS {a['mean']:.4f} +- {a['se']:.4f} (dt {ref['dem_case']['dem']['dt']:g}) vs "
          f"{b['mean']:.4f} +- {b['se']:.4f} (recommended): {d:+.4f} +- {se:.4f}")
    with open(os.path.join(HERE, "dem", pid + ".dt_check.json"), "w") as f:
        json.dump(out, f, indent=1)
        f.write("\n")


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
