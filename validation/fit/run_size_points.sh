#!/usr/bin/env bash
# DEM size intruders for the rheology-size fit (physics.md §8 D1): the shear-cell scene
# (cases/shear_cell_dem.toml, 9 mm acetate, 8 x 6 x 15 d) under FULL gravity, so that equal-size
# intruders (r = 1) do not move and only size drives them (validation/fit/size_intruder_check.md
# §3A/B: modified gravity makes r = 1 sink as fast as r = 0.5). 32 intruders of the bulk density,
# CP 1000 Pa on the lid, stiffness 1e-2, 120 strains; the velocity is the scene's fixed-window
# estimator over 100 strains from strain 15 (unbiased when diffusion dominates the drift).
# One run per (r, U, seed); each writes size/r<r>_U<U>_s<seed>.json (the `segflow dem --json`
# summary) and .h5 (not committed). The fit: `segflow calibrate --fit-only` (see NOTES.md).
#   usage: validation/fit/run_size_points.sh [path/to/segflow] [r:U:seed ...]
#   default points: r = 0.5, 0.6, 0.75, 0.9, 1 at U = 6 m/s, and r = 0.5 at U = 3, 10 m/s
set -euo pipefail
SEGFLOW=$(realpath "${1:-build/segflow}")
shift || true
HERE=$(cd "$(dirname "$0")" && pwd)
mkdir -p "$HERE/size"
POINTS=("$@")
[ ${#POINTS[@]} -eq 0 ] && POINTS=(0.5:6:1 0.75:6:1 0.9:6:1 1.0:6:1 0.6:6:1 0.5:3:1 0.5:10:1)
for pt in "${POINTS[@]}"; do
  IFS=: read -r R U SEED <<< "$pt"
  NAME="r${R}_U${U}_s${SEED}"
  [ -n "${SKIP_EXISTING:-}" ] && [ -s "$HERE/size/$NAME.json" ] && continue
  nice -n 10 "$SEGFLOW" dem --case shear_cell_dem --quiet --threads 1 --json --out "$HERE/size/$NAME.h5" \
    --set shear.gravity=full shear.pressure=1000 stiffness.factor=1e-2 intruder.rho=1300 intruder.count=32 \
          shear.strain=120 intruder.fit_from_strain=15 intruder.window_strain=100 \
          intruder.d_ratio=$R shear.wall_velocity=$U shear.seed=$SEED \
    > "$HERE/size/$NAME.json.tmp"
  mv "$HERE/size/$NAME.json.tmp" "$HERE/size/$NAME.json"
  echo "size $NAME $(date +%T)"
done
