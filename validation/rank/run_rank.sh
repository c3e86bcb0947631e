#!/usr/bin/env bash
# Regenerates validation/rank/: `segflow rank` (issue 13 §3, thesis Ch. 3) on data segflow has.
#   1. a continuum RPM sweep of cases/tumbler.toml (3-18 RPM, 6 points) at two density ratios,
#      rho_light/rho_heavy = 2500/7900 = 0.316 and 2500/5000 = 0.5, with the case's `rheology` closure;
#   2. the ranking of every closure on that sweep;
#   3. the same with the stored DEM reference (validation/tumbler_dem/dem_reference.json) added.
# All of it is UNBAFFLED: neither the continuum tumbler nor the stored DEM run has the thesis' baffle.
# Usage: validation/rank/run_rank.sh [path/to/segflow]   (default: build/segflow)
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
bin=${1:-$root/build/segflow}
cd "$here"
"$bin" sweep --case tumbler --vary flow.rpm=3:18:6 --vary species2.rho=7900,5000 --jobs 1 --quiet \
  --out sweep_tumbler_density.csv > /dev/null
"$bin" rank sweep_tumbler_density.csv --case tumbler --out rank_continuum > rank_continuum.txt
"$bin" rank sweep_tumbler_density.csv ../tumbler_dem/dem_reference.json --case tumbler \
  --out rank_continuum_and_dem > rank_continuum_and_dem.txt
echo "wrote $(ls "$here" | tr '\n' ' ')"
