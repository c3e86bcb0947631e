#!/usr/bin/env bash
# `segflow rank` (issue 13 §3) on the baffled DEM drum's period-averaged IS (baffle_rank.csv, from
# summarise.sh): f/f_crit of every closure at each run's conditions (measured angle and layer
# shear rate), Spearman |r_s| between IS and f/f_crit; for each mixture alone (the closures'
# f/f_crit are not comparable across a density and a size pair).
# Usage: validation/baffle/rank_baffle.sh [path/to/segflow]   (default: build/segflow)
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
bin=$(realpath "${1:-$here/../../build/segflow}")
cd "$here"
for mix in density size; do
  { head -1 baffle_rank.csv; grep "^\"${mix}_" baffle_rank.csv || true; } > "rank_input_$mix.csv"
  if [ "$(wc -l < "rank_input_$mix.csv")" -gt 3 ]; then
    "$bin" rank "rank_input_$mix.csv" --out "rank_baffle_$mix" > "rank_baffle_$mix.txt" 2>&1 || cat "rank_baffle_$mix.txt"
  fi
done
