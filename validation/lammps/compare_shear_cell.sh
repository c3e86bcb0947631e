#!/usr/bin/env bash
# segflow's own DEM shear cell against the same scene exported to LAMMPS, run there, and measured
# back by segflow (issue 16 §2). Both sides use the elastic Hertz + Walton-Braun(=Mindlin) law,
# the one pair_style granular reproduces exactly. Usage (from the repository root):
#   validation/lammps/compare_shear_cell.sh [BUILD_DIR] [RANKS] [extra --set ...]
# Writes validation/lammps/shear_cell_{segflow,lammps}.json and prints the comparison.
set -euo pipefail
build=${1:-build}
ranks=${2:-2}
shift $(( $# > 2 ? 2 : $# ))
seg=$(realpath "$build/segflow")
here=$(cd "$(dirname "$0")" && pwd)
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
sets=(--set 'dem.normal_law="hertz"' "$@")
run=$(mktemp -d)
trap 'rm -rf "$run"' EXIT
echo "uptime: $(uptime)"
/usr/bin/time -f "segflow dem: wall %e s, cpu %U+%S s" nice -n 10 "$seg" dem --case shear_cell_dem "${sets[@]}" --threads 1 \
  --quiet --json --out "$run/own.h5" > "$here/shear_cell_segflow.json"
"$seg" dem export --format lammps shear_cell_dem "$run" "${sets[@]}" > /dev/null
(cd "$run" && /usr/bin/time -f "lammps ($ranks ranks): wall %e s, cpu %U+%S s" nice -n 10 \
  mpirun -n "$ranks" --oversubscribe lmp -in in.segflow -log log.lammps -screen none)
"$seg" dem measure --lammps-dump "$run/dump.segflow" --case shear_cell_dem "${sets[@]}" --json \
  --out "$run/lammps.h5" > "$here/shear_cell_lammps.json"
for k in mu_eff phi z gap temperature shear_rate inertia_number pressure; do
  jq -r --arg k "$k" --slurpfile l "$here/shear_cell_lammps.json" \
    '[$k, .[$k], .[$k+"_se"], $l[0][$k], $l[0][$k+"_se"]] | @tsv' "$here/shear_cell_segflow.json"
done | awk -F'\t' '{d=$4-$2; se=sqrt($3*$3+$5*$5); printf "%-15s segflow %.5g +- %.2g   lammps %.5g +- %.2g   diff %+.2f %% = %+.1f SE\n", $1, $2, $3, $4, $5, 100*d/$2, d/se}'
