#!/usr/bin/env bash
# `segflow rank` (issue 13 §3) on the baffled DEM drum's period-averaged IS (baffle_rank.csv, from
# summarise.sh: IS from revolution 3 on): f/f_crit of every closure at each run's conditions
# (measured angle and layer shear rate), Spearman |r_s| between IS and f/f_crit; for the density
# family (equal diameters: glass/steel and the other density ratios) and the size family (equal
# densities: d_s/d_l 0.6-0.9) apart (the closures' f/f_crit are not comparable across them).
# Unbaffled runs (label *nobaffle*) are left out, and so are runs repeated at the same conditions for
# longer (size_rpm16, 5 revolutions, and size075_rpm16, 6: superseded by size075long_rpm16, 12).
# Usage: validation/baffle/rank_baffle.sh [path/to/segflow]   (default: build/segflow)
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
bin=$(realpath "${1:-$here/../../build/segflow}")
cd "$here"
# columns: label,IS,IS_se,drum_diameter_m,rpm,fill,rho1,rho2,d1,d2,theta,shear_rate
for mix in density size; do
  { head -1 baffle_rank.csv
    awk -F, -v mix="$mix" 'NR > 1 && $1 !~ /nobaffle/ && $1 != "\"size_rpm16\"" && $1 != "\"size075_rpm16\"" && ((mix == "density" && $9 == $10) || (mix == "size" && $7 == $8))' baffle_rank.csv
  } > "rank_input_$mix.csv"
  if [ "$(wc -l < "rank_input_$mix.csv")" -gt 3 ]; then
    "$bin" rank "rank_input_$mix.csv" --out "rank_baffle_$mix" > "rank_baffle_$mix.txt" 2>&1 || cat "rank_baffle_$mix.txt"
  fi
done
