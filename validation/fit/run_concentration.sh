#!/usr/bin/env bash
# Density segregation at finite concentration in segflow's DEM shear cell (issue 12 §2; the open item (i)
# of validation/matrix/NOTES.md "Why points miss": the closures are fitted to dilute intruders, the drums
# run 50/50 mixtures). Same cell and settings as run_density_ratio.sh / the dem-fit k runs (modified
# gravity, 6 x 5 x 12 d, stiffness 1e-4, 20 strains, settle 6), heavy species of density RHO on the
# 1300 kg/m^3 bulk: 2470 (ratio 1.9, acetate/glass) and 4108 (3.16, glass/steel); lid pressure P
# (117 Pa: the k runs) and wall speed U; 14 strains.
#   F = 0        : eight intruders (upper band), the dilute limit
#   F = 0.2, 0.5 : intruder.fraction=F, placed at random through the bed
# Every run: intruder.force=mixture, i.e. every free grain feels (rho_i - rho_mean) V g, so the body
# forces sum to zero and a mixed bed carries the lid's pressure, uniform, as the dilute cell does; the
# force difference between the species is (rho_h - rho_l) V g at every F (F = 0: the k runs' "net",
# to 2 %). (The net force on the heavy grains alone would add 360-860 Pa of lithostatic load at F = 0.5
# to the lid's 117 Pa and the shear localises under the lid: measured, session 9.) The force starts at
# strain 6 (intruder.force_from_strain=6), when the mixed bed shears steadily: switched on at the
# compaction's end, the estimator sees 1-2 strains of the bed's bounce (session 9), and from the start
# the heavy grains fall through the loose fill while the lid lowers.
# Each run keeps its HDF5 (the heavy grains' heights per sample) for concentration.py, which extracts
# w_s from the heavy species' drift in the core. Outputs concentration/rho<R>_F<F>_P<P>_U<U>_s<seed>.json
# and .h5 (not committed; concentration.py reduces it to <run>.drift.json, which is).
#   usage: nice -n 10 validation/fit/run_concentration.sh [path/to/segflow]
#   env: SEEDS (default "1 2 3 4"), RHOS ("2470 4108"), FS ("0 0.2 0.5"), P (117), U (1.2);
#        CAL=1: the F = 0 runs in the k runs' own protocol instead (net force from the start, 20 strains),
#        named ..._cal_s<seed> (a check of the estimator and of the protocol, concentration.py --cal)
set -euo pipefail
SEGFLOW=$(realpath "${1:-build/segflow}")
HERE=$(cd "$(dirname "$0")" && pwd)
mkdir -p "$HERE/concentration"
P=${P:-117}; U=${U:-1.2}
for seed in ${SEEDS:-1 2 3 4}; do for rho in ${RHOS:-2470 4108}; do for F in ${FS:-0 0.2 0.5}; do
  out=$HERE/concentration/rho${rho}_F${F}_P${P}_U${U}_s$seed
  if [ -n "${CAL:-}" ]; then [ "$F" = 0 ] || continue; out=$HERE/concentration/cal/rho${rho}_F0_P${P}_U${U}_cal_s$seed; fi
  [ -s "$out.json" ] && continue
  mkdir -p "$(dirname "$out")"
  if [ "$F" = 0 ]; then mix=(); else mix=(intruder.fraction=$F); fi
  force=(intruder.force=mixture intruder.force_from_strain=6 shear.strain=14 intruder.fit_from_strain=6.5)
  [ -n "${CAL:-}" ] && force=(shear.strain=20 intruder.fit_from_strain=4)
  OMP_NUM_THREADS=1 "$SEGFLOW" dem --case shear_cell_dem --quiet --threads 1 --json --out "$out.h5" \
    --set stiffness.factor=1e-4 shear.length_x=6 shear.length_z=5 shear.depth=12 shear.core_margin=3 \
          shear.pressure=$P shear.wall_velocity=$U shear.settle_strain=6 "${force[@]}" \
          shear.seed=$seed intruder.rho=$rho "${mix[@]}" \
          > "$out.json.tmp"
  mv "$out.json.tmp" "$out.json"
  echo "concentration $(basename "$out") $(date +%T)"
done; done; done
