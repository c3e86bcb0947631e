#!/usr/bin/env bash
# The shipped default closure parameter set, models/parameter_sets/dem-fit.toml, from segflow's own
# DEM (src/physics.md §8 D1; validation, not CI: about 1 h of CPU on one core):
#   1. density intruders, 7 wall speeds (run_dem_points.sh: CP 117 Pa, modified gravity, 6 x 5 x 12 d);
#   2. size intruders r = 0.5, 0.6, 0.75, 0.9, 1 at U = 6 m/s (run_size_points.sh: full gravity, 1000 Pa);
#   3. segflow calibrate --runs ...: the fits and the set (dem_calibration.{toml,json},
#      dem_calibration_points.csv); then copy dem_calibration.toml to models/parameter_sets/dem-fit.toml.
#   usage: validation/fit/run_calibration.sh [path/to/segflow]
#   FIT_ONLY=1: refit the committed dem_calibration_points.csv (seconds; gives the shipped set).
# The size term's I-saturation A_I is not in these points (one I): it is fitted to the DEM baffled
# drum by size_drum.py (size_drum.json, A_I_shipped) and held there (--fix A_I=...) while A, C are fitted.
set -euo pipefail
SEGFLOW=$(realpath "${1:-build/segflow}")
HERE=$(cd "$(dirname "$0")" && pwd)
cd "$HERE"  # relative paths in the outputs
A_I=$(python3 -c "import json; print(repr(json.load(open('size_drum.json'))['A_I_shipped']))")
if [ -n "${FIT_ONLY:-}" ]; then
  "$SEGFLOW" calibrate --points dem_calibration_points.csv --name dem-fit --fix A_I=$A_I --out dem_calibration > dem_calibration.txt 2>&1
  exit 0
fi
./run_dem_points.sh "$SEGFLOW"
./run_size_points.sh "$SEGFLOW" 0.5:6:1 0.75:6:1 0.9:6:1 1.0:6:1 0.6:6:1
"$SEGFLOW" calibrate --runs dem/U0.15.h5 dem/U0.25.h5 dem/U0.4.h5 dem/U0.7.h5 dem/U1.2.h5 dem/U2.0.h5 dem/U2.4.h5 \
  size/r0.5_U6_s1.h5 size/r0.6_U6_s1.h5 size/r0.75_U6_s1.h5 size/r0.9_U6_s1.h5 size/r1.0_U6_s1.h5 \
  --name dem-fit --fix A_I=$A_I --out dem_calibration > dem_calibration.txt 2>&1
