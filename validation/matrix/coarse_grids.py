#!/usr/bin/python3
"""Record, for the `matrix` ctest label (tests/matrix/test_matrix_points.cpp), each matrix point's
coarsest grid whose steady IS stays within 0.005 of the case's own 28-streamtube grid, with that
IS, the default-grid IS and the DEM reference's multi-seed IS (dem/<id>.multi.json, references.py);
writes tests/matrix/recorded_points.inc.
Candidates: 8, 10, 12, 14, 16, 20 streamtubes (2 M columns). Runs the cases as they are (their
flow.layer_exchange). Usage: coarse_grids.py [build/segflow]
"""
import csv
import json
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
CANDIDATES = [8, 10, 12, 14, 16, 20]


def steady_is(exe, pid, m):
    out = subprocess.run([exe, "--case", os.path.join(ROOT, "cases", f"matrix_{pid}.toml"), "--json", "--quiet", "--no-plots",
                          "--set", f"numerics.cells_across={m}"], check=True, capture_output=True, text=True, cwd="/tmp")
    return json.loads(out.stdout)["IS_steady"]


def main():
    exe = os.path.abspath(sys.argv[1]) if len(sys.argv) > 1 else os.path.join(ROOT, "build", "segflow")
    lines = ["// Written by validation/matrix/coarse_grids.py; do not edit (re-run it after a deliberate change).",
             "const Recorded kRecordedPoints[] = {"]
    for p in csv.DictReader(open(os.path.join(HERE, "points.csv"))):
        pid = p["id"]
        rp = os.path.join(HERE, "dem", pid + ".json")
        if not os.path.exists(rp) or not os.path.exists(os.path.join(ROOT, "cases", f"matrix_{pid}.toml")):
            continue
        dem = json.load(open(os.path.join(HERE, "dem", pid + ".multi.json")))["IS"]  # references.py
        full = steady_is(exe, pid, 28)
        for m in CANDIDATES + [28]:
            v = full if m == 28 else steady_is(exe, pid, m)
            if abs(v - full) <= 0.005:
                break
        print(f"{pid}: {m} tubes IS {v:.6f}, 28 tubes {full:.6f}, DEM {dem:.6f}", flush=True)
        lines.append(f'    {{"{pid}", {m}, {v:.6f}, {full:.6f}, {dem:.6f}}},')
    lines.append("};")
    with open(os.path.join(ROOT, "tests", "matrix", "recorded_points.inc"), "w") as f:
        f.write("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
