#!/usr/bin/python3
"""Two sets of DEM references of the matrix, point by point: the same drum run again with one thing
changed. Reads A/ID.steady.json and B/ID.steady.json for every ID in B (folders under
validation/matrix/), and results.csv for the continuum's default IS. Prints per point both DEM IS
with their SE, B - A over the combined SE, and the continuum - DEM difference against each.
The stored sets (NOTES.md, "DEM reference checks"):
  dem/            the references: seed 1, dem.dt = 5e-5 s (21 steps per glass contact)
  dem_dt0/        seed 1 at the engine's recommended step (dem.dt = 0)
  dem_seed2/      seed 2 at 5e-5 s           dem_dt0_seed2/  seed 2 at the recommended step
Regenerate a set in a clone of the repository with its change made (points.csv dt column set to 0,
or `seed = 2` in cases/matrix_dem.toml), one queue per core:
  MATRIX_WORK=/tmp/m nice -n 10 validation/matrix/run_dem.sh build/segflow --force --no-commit ID
then copy the clone's validation/matrix/dem/ID{,.steady}.json into the set's folder.
Usage: compare_references.py [A=dem] [B=dem_dt0]"""
import csv
import glob
import json
import math
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
A = sys.argv[1] if len(sys.argv) > 1 else "dem"
B = sys.argv[2] if len(sys.argv) > 2 else "dem_dt0"


def load(folder, pid, suffix):
    return json.load(open(os.path.join(HERE, folder, pid + suffix)))


def label(folder, pid):
    ref = load(folder, pid, ".json")
    seed = ref["dem_case"]["tumbler"]["seed"]
    return f"dt {ref['dem_summary']['dt']:.3g} seed {seed}"


cont = {r["id"]: float(r["IS_def"]) for r in csv.DictReader(open(os.path.join(HERE, "results.csv")))}
print(f"A = {A}, B = {B}")
print(f"{'id':14} {'A':>18} {'IS A':>16} {'B':>18} {'IS B':>16} {'B - A':>8} {'/SE':>5} "
      f"{'cont - A':>9} {'cont - B':>9}")
for path in sorted(glob.glob(os.path.join(HERE, B, "*.steady.json"))):
    pid = os.path.basename(path)[: -len(".steady.json")]
    a, b = load(A, pid, ".steady.json"), load(B, pid, ".steady.json")
    d, se = b["IS"] - a["IS"], math.hypot(a["IS_se"], b["IS_se"])
    c = cont.get(pid, float("nan"))
    print(f"{pid:14} {label(A, pid):>18} {a['IS']:.4f} +- {a['IS_se']:.4f} {label(B, pid):>18} "
          f"{b['IS']:.4f} +- {b['IS_se']:.4f} {d:+8.4f} {d / se:+5.1f} {c - a['IS']:+9.4f} {c - b['IS']:+9.4f}")
