#!/usr/bin/env bash
# A B A B timing of two segflow binaries on one DEM case, one thread, CPU time per run.
#   bash validation/dem/bench_ab.sh A_BINARY B_BINARY [runs=3] [case=shear_box_bench_dem] [--set k=v ...]
# Prints per run: particle-steps per CPU-second and per wall-second, the pair-force timer, and the
# final top-wall force (to 17 digits: equal lines mean the two binaries computed the same bits).
set -euo pipefail
A=$1; B=$2; runs=${3:-3}; case=${4:-shear_box_bench_dem}; shift $(( $# < 4 ? $# : 4 ))
work=$(mktemp -d /tmp/segflow-ab.XXXXXX)
trap 'rm -rf "$work"' EXIT
echo "load before: $(cut -d' ' -f1-3 /proc/loadavg)"
for r in $(seq 1 "$runs"); do
  for tag in A B; do
    bin=$A; [ "$tag" = B ] && bin=$B
    "$bin" dem --case "$case" --threads 1 --json --quiet --out "$work/$tag.h5" "$@" > "$work/$tag.json"
    python3 - "$work/$tag.json" "$tag" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
t = d.get("time_split", {})
f = d.get("wall_force_top", [float("nan")] * 3)
print(f"{sys.argv[2]} cpu {d['particle_steps_per_cpu_s']:.4e} wall {d['particle_steps_per_s']:.4e} "
      f"pair {t.get('pair_forces', 0):.3f} s  Ftop {f[0]:.17g} {f[2]:.17g}")
PY
  done
done
echo "load after: $(cut -d' ' -f1-3 /proc/loadavg)"
