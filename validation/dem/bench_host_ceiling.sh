#!/usr/bin/env bash
# What two cores of this host give two independent one-thread DEM runs (issue 15): each round runs
# the case alone, then two copies at once, and prints each copy's particle-steps per CPU-second over
# the solo run's. Ratios near 1 mean the two virtual cores are two whole cores for separate
# processes, so a two-thread run that uses more CPU than one thread loses it in segflow's own
# threaded path (sharing, barriers), not to the host; the sum is the two-thread ceiling.
#   bash validation/dem/bench_host_ceiling.sh BINARY [rounds=4] [case=shear_box_bench_dem]
set -euo pipefail
bin=$1; rounds=${2:-4}; case=${3:-shear_box_bench_dem}
work=$(mktemp -d /tmp/segflow-ceiling.XXXXXX)
trap 'rm -rf "$work"' EXIT
echo "uptime before: $(uptime)"
run() { "$bin" dem --case "$case" --threads 1 --set dem.thread_policy=fixed --json --quiet --out "$work/$1.h5" > "$work/$1.json"; }
for r in $(seq 1 "$rounds"); do
  run solo
  run a & run b; wait
  python3 - "$work" "$r" <<'PY'
import json, sys
w, r = sys.argv[1], sys.argv[2]
k = "particle_steps_per_cpu_s"
s, a, b = (json.load(open(f"{w}/{t}.json"))[k] for t in ("solo", "a", "b"))
print(f"round {r} solo {s:.3e}  together {a:.3e} {b:.3e}  per-copy ratio {a/s:.3f} {b/s:.3f}  ceiling {(a+b)/s:.2f}")
PY
done
echo "uptime after: $(uptime)"
