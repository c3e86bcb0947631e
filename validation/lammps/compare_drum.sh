#!/usr/bin/env bash
# segflow's own DEM drum against the same drum exported to LAMMPS, run there, and measured back by
# the tumbler scene in replay mode (issue 16 §2). Both sides use the damped Hertz law (Tsuji
# dashpot, e = 0.5; LAMMPS gets lammps_restitution_for(e)) + Walton-Braun (= mindlin/force).
# Usage (from the repository root):
#   validation/lammps/compare_drum.sh [BUILD_DIR] [RANKS] [extra --set ...]
# Writes validation/lammps/drum_{segflow,lammps}.json and prints the comparison.
set -euo pipefail
build=${1:-build}
ranks=${2:-2}
shift $(( $# > 2 ? 2 : $# ))
seg=$(realpath "$build/segflow")
here=$(cd "$(dirname "$0")" && pwd)
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
# An R = 10 d drum (~540 particles, 3 d slice) at the Froude number of tumbler_dem (16 RPM at
# R = 14 d -> 19 RPM), started mixed, 4 revolutions, layer and phase averages from revolution 1.
sets=(--set tumbler.radius=10 --set tumbler.depth=3 --set tumbler.particles=540 --set tumbler.rpm=19
      --set tumbler.revolutions=4 --set tumbler.layer_from_revolution=1 --set 'tumbler.initial="mixed"'
      --set 'dem.normal_law="hertz_damped"' --set contact.restitution=0.5 "$@")
run=$(mktemp -d)
trap 'rm -rf "$run"' EXIT
echo "uptime: $(uptime)"
/usr/bin/time -f "segflow dem: wall %e s, cpu %U+%S s" nice -n 10 "$seg" dem --case tumbler_dem "${sets[@]}" --threads 1 \
  --quiet --json --out "$run/own.h5" > "$here/drum_segflow.json"
"$seg" dem export --format lammps tumbler_dem "$run" "${sets[@]}" > /dev/null
# RANKS = 1 runs plain lmp: on a loaded 2-core box two oversubscribed ranks are ~20x slower
# (src/dem/lammps/NOTES.md); the deck is the same.
launch=(mpirun -n "$ranks" --oversubscribe)
[ "$ranks" = 1 ] && launch=()
(cd "$run" && /usr/bin/time -f "lammps ($ranks ranks): wall %e s, cpu %U+%S s" nice -n 10 \
  "${launch[@]}" lmp -in in.segflow -log log.lammps -screen none)
"$seg" dem measure --lammps-dump "$run/dump.segflow" --case tumbler_dem "${sets[@]}" --json \
  --out "$run/lammps.h5" > "$here/drum_lammps.json"
for k in IS_steady dynamic_angle; do
  jq -r --arg k "$k" --slurpfile l "$here/drum_lammps.json" \
    '[$k, .[$k], .[$k+"_se"], $l[0][$k], $l[0][$k+"_se"]] | @tsv' "$here/drum_segflow.json"
done | awk -F'\t' '{d=$4-$2; se=sqrt($3*$3+$5*$5); printf "%-15s segflow %.5g +- %.2g   lammps %.5g +- %.2g   diff %+.2f %% = %+.1f SE\n", $1, $2, $3, $4, $5, 100*d/$2, d/se}'
for k in fill phi_bed boxes IS_random_mixing layer_thickness layer_shear_rate surface_speed; do
  jq -r --arg k "$k" --slurpfile l "$here/drum_lammps.json" '[$k, .[$k], $l[0][$k]] | @tsv' "$here/drum_segflow.json"
done | awk -F'\t' '{printf "%-17s segflow %.5g   lammps %.5g   diff %+.2f %%\n", $1, $2, $3, 100*($3-$2)/$2}'
