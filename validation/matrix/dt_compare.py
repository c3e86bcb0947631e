#!/usr/bin/python3
"""DEM time-step check of the matrix references: each point rerun at the engine's recommended step
(dem.dt = 0, silent) beside its stored reference at dem.dt = 5e-5 s (21 steps per glass contact).
Reads dem/ID.steady.json (stored) and dem_dt0/ID.steady.json (rerun: same case, seed and
revolutions, only dt differs), and results.csv for the continuum's default IS. Prints, per point,
both DEM IS with SE, their difference / its SE, and the continuum - DEM difference against each.
Regenerate the reruns (one queue per core, in a clone whose points.csv has dt = 0 on every row):
  MATRIX_WORK=/tmp/m nice -n 10 validation/matrix/run_dem.sh build/segflow --force --no-commit ID
then copy that clone's validation/matrix/dem/ID{,.steady}.json into dem_dt0/.
Usage: dt_compare.py"""
import csv
import glob
import json
import math
import os

HERE = os.path.dirname(os.path.abspath(__file__))


def steady(folder, pid):
    return json.load(open(os.path.join(HERE, folder, pid + ".steady.json")))


def dt_of(folder, pid):
    return json.load(open(os.path.join(HERE, folder, pid + ".json")))["dem_summary"].get("dt")


cont = {r["id"]: float(r["IS_def"]) for r in csv.DictReader(open(os.path.join(HERE, "results.csv")))}
print(f"{'id':15} {'dt stored':>9} {'IS stored':>16} {'dt rerun':>9} {'IS rerun':>16} {'rerun-stored':>13} "
      f"{'/SE':>5} {'cont-DEM stored':>15} {'cont-DEM rerun':>14}")
for path in sorted(glob.glob(os.path.join(HERE, "dem_dt0", "*.steady.json"))):
    pid = os.path.basename(path)[: -len(".steady.json")]
    a, b = steady("dem", pid), steady("dem_dt0", pid)
    d = b["IS"] - a["IS"]
    se = math.hypot(a["IS_se"], b["IS_se"])
    c = cont.get(pid, float("nan"))
    print(f"{pid:15} {dt_of('dem', pid):9.3g} {a['IS']:.4f} +- {a['IS_se']:.4f} {dt_of('dem_dt0', pid):9.3g} "
          f"{b['IS']:.4f} +- {b['IS_se']:.4f} {d:+13.4f} {d / se:+5.1f} {c - a['IS']:+15.4f} {c - b['IS']:+14.4f}")
