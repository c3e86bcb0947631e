#!/usr/bin/env bash
# Particle trajectories of a matrix DEM drum for the diffusivity check (issue 12 §2 "Diffusion"):
# the drum scene records no trajectories, but its checkpoint holds every particle's position and
# velocity, so a chain of short restarts (--restart / --checkpoint) samples them at a fixed lag.
#   nice -n 10 validation/matrix/msd_chain.sh ID [N] [PER_REV] [build/segflow]
# Continues point ID from $MATRIX_WORK/ID.ckpt.h5 (written by run_dem.sh) by N steps of 1/PER_REV
# revolution (defaults 160 and 160: one revolution) into $MATRIX_WORK/msd_ID/ck_0000.h5 ... ck_N.h5.
# The point's own reference and checkpoint are not touched. Then: validation/matrix/msd.py ID.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
id=$1; n=${2:-160}; per=${3:-160}; exe=$(readlink -f "${4:-$root/build/segflow}")
work=${MATRIX_WORK:-/tmp/segflow_matrix_dem}
out=$work/msd_$id
mkdir -p "$out"
cp "$exe" "$out/segflow"
cp "$work/$id.ckpt.h5" "$out/ck_0000.h5"
row=$(grep "^$id," "$here/points.csv")
IFS=, read -r _ _ rpm _ np x r rho1 rho2 _ dt _ <<<"$row"
r0=$(python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['dem_summary']['revolutions'])" "$here/dem/$id.json")
echo "$(date -u +%FT%TZ) $id: from revolution $r0, $n steps of 1/$per revolution" | tee "$out/log"
start=$(date +%s.%N)
cpu0=$(awk '{print $14 + $15 + $16 + $17}' /proc/$$/stat)
for k in $(seq 1 "$n"); do
  prev=$(printf "%s/ck_%04d.h5" "$out" $((k - 1)))
  next=$(printf "%s/ck_%04d.h5" "$out" "$k")
  revs=$(python3 -c "print(repr($r0 + $k / $per))")
  ( cd "$root" && OMP_NUM_THREADS=1 "$out/segflow" dem --case cases/matrix_dem.toml --threads 1 --quiet \
      --set tumbler.rpm=$rpm --set tumbler.particles=$np --set tumbler.species2_fraction=$x \
      --set species2.d_ratio=$r --set material.rho=$rho1 --set species2.rho=$rho2 --set dem.dt=$dt \
      --set tumbler.random_mixing_samples=1 --set tumbler.revolutions=$revs \
      --restart "$prev" --checkpoint "$next" --out "$out/last.h5" > /dev/null 2>> "$out/log" )
done
cpu1=$(awk '{print $14 + $15 + $16 + $17}' /proc/$$/stat)
echo "$(date -u +%FT%TZ) done: wall $(python3 -c "import time; print(round(time.time() - $start, 1))") s, cpu $(python3 -c "print(($cpu1 - $cpu0) / $(getconf CLK_TCK))") s" | tee -a "$out/log"
