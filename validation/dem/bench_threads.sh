#!/usr/bin/env bash
# Two threads against one, alternated: T1 (--threads 1), T2a (--threads 2, dem.thread_policy =
# adaptive, the default) and T2f (--threads 2, fixed), repeated `runs` times in that order.
#   bash validation/dem/bench_threads.sh BINARY [runs=3] [case=shear_box_bench_dem] [--set k=v ...]
# Prints per run the wall and CPU particle-steps per second, the threads the force pass used on
# average, and the 1-min load before the run; then min/median/max of each wall speed-up over the
# T1 run of the same round. `steal` is the CPU time the hypervisor gave to other guests while the
# run was on (both virtual cores, /proc/stat): a run whose steal is a sizeable part of its wall
# time did not have two whole cores.
set -euo pipefail
bin=$1; runs=${2:-3}; case=${3:-shear_box_bench_dem}; shift $(( $# < 3 ? $# : 3 ))
work=$(mktemp -d /tmp/segflow-threads.XXXXXX)
trap 'rm -rf "$work"' EXIT
echo "uptime before: $(uptime)"
for r in $(seq 1 "$runs"); do
  for tag in T1 T2a T2f; do
    case $tag in
      T1) args=(--threads 1 --set dem.thread_policy=fixed) ;;
      T2a) args=(--threads 2 --set dem.thread_policy=adaptive) ;;
      T2f) args=(--threads 2 --set dem.thread_policy=fixed) ;;
    esac
    load=$(cut -d' ' -f1 /proc/loadavg)
    steal0=$(awk '/^cpu /{print $9}' /proc/stat)
    "$bin" dem --case "$case" "${args[@]}" --json --quiet --out "$work/$tag.h5" "$@" > "$work/$tag.json"
    steal=$(( $(awk '/^cpu /{print $9}' /proc/stat) - steal0 ))
    python3 - "$work/$tag.json" "$tag" "$r" "$load" "$steal" "$(getconf CLK_TCK)" >> "$work/rows.txt" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
print(sys.argv[3], sys.argv[2], d["particle_steps_per_s"], d["particle_steps_per_cpu_s"],
      d.get("mean_threads", float("nan")), sys.argv[4], int(sys.argv[5]) / int(sys.argv[6]),
      d["wall_time"])
PY
    tail -1 "$work/rows.txt" | awk '{printf "round %s %-3s wall %.4e cpu %.4e mean_threads %.2f load %s steal %.2f s of %.2f s\n", $1, $2, $3, $4, $5, $6, $7, $8}'
  done
done
python3 - "$work/rows.txt" <<'PY'
import sys, statistics
rows = [l.split() for l in open(sys.argv[1])]
wall = {(r[0], r[1]): float(r[2]) for r in rows}
for tag in ("T2a", "T2f"):
    s = sorted(wall[(k, tag)] / wall[(k, "T1")] for k, t in wall if t == tag)
    print(f"{tag}/T1 wall speed-up: min {s[0]:.2f} median {statistics.median(s):.2f} max {s[-1]:.2f}")
PY
echo "uptime after: $(uptime)"
