#!/usr/bin/env bash
# The density term's ratio dependence against segflow's DEM (issue 12 §2, validation/matrix/NOTES.md):
# the dem-fit k comes from intruders at rho_h/rho_l = 2 only (run_dem_points.sh), so the closure's
# (rho - 1)/sqrt(rho) growth between the matrix's ratios 1.9 (acetate/glass) and 3.2 (glass/steel)
# is the thesis' form, not a fit. Same cell and settings as run_dem_points.sh (CP 117 Pa, modified
# gravity, 6 x 5 x 12 d, 8 intruders), intruder density 2470 (ratio 1.9), 2600 (2: seed 2 beside
# the stored seed-1 dem/U*.json) and 4108 (3.16) at U = 0.7 and 1.2 m/s (I ~ 0.25 and 0.40, the
# drum layer's range), seeds 1 and 2. Outputs density_ratio/rho<R>_U<U>_s<seed>.json; compared in
# validation/fit/density_ratio.py. 10 runs of ~0.5-1.5 min CPU each, one thread (SEEDS="1" for the first 4).
# The stored set (density_ratio.json): seeds 1-2 at both U, then SEEDS="3 4 5 6 7 8" US=1.2 (at U = 0.7 the
# 3.16 intruders leave the 6 d core before the fit window starts: 5 and 0 of 8 fitted, see density_ratio.py).
#   usage: nice -n 10 validation/fit/run_density_ratio.sh [path/to/segflow]
set -euo pipefail
SEGFLOW=$(realpath "${1:-build/segflow}")
HERE=$(cd "$(dirname "$0")" && pwd)
mkdir -p "$HERE/density_ratio"
for seed in ${SEEDS:-1 2}; do for rho in 2470 2600 4108; do
  for U in ${US:-0.7 1.2}; do
    [ $rho = 2600 ] && [ $seed = 1 ] && continue  # stored: dem/U$U.json
    out=$HERE/density_ratio/rho${rho}_U${U}_s$seed
    [ -e "$out.json" ] && continue
    OMP_NUM_THREADS=1 "$SEGFLOW" dem --case shear_cell_dem --quiet --threads 1 --json --out "/tmp/segflow_density_ratio_${rho}_$U.h5" \
      --set stiffness.factor=1e-4 shear.length_x=6 shear.length_z=5 shear.depth=12 shear.core_margin=3 \
            shear.wall_velocity=$U shear.strain=20 shear.settle_strain=6 intruder.fit_from_strain=4 shear.seed=$seed \
            intruder.rho=$rho > "$out.json.tmp"
    mv "$out.json.tmp" "$out.json"
  done
done; done
