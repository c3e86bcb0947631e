#!/usr/bin/env bash
# Two threads, the owner-computes force pass against the slot pass (issue 15, session 9), A B
# alternated with one thread as the reference of each round:
#   bash validation/dem/bench_threads_ab.sh BINARY [rounds=5] [case=shear_box_bench_dem] [--set k=v ...]
# Each round runs T1 (1 thread), S2 (2 threads, dem.force_pass=slots) and O2 (2 threads,
# dem.force_pass=owner), all with dem.thread_policy=fixed; odd rounds in the order T1 S2 O2, even
# rounds T1 O2 S2. With OLD=path/to/older/segflow in the environment, each round also runs that
# binary at 1 and 2 threads (OT1, OT2: its default force pass), so that a binary from before
# session 9 can be compared as well. Per run: wall and CPU particle-steps per second, the CPU time
# and wall time, the hypervisor steal time (both virtual cores, /proc/stat) and the 1-min load
# before the run; then min/median/max of each 2-thread wall speed-up over its round's 1-thread
# run, and of O2/S2 per round. `uptime` before and after. Only an idle machine gives speed-ups
# worth quoting: check that load and steal stay near zero.
set -euo pipefail
bin=$1; rounds=${2:-5}; case=${3:-shear_box_bench_dem}; shift $(( $# < 3 ? $# : 3 ))
work=$(mktemp -d /tmp/segflow-threads-ab.XXXXXX)
trap 'rm -rf "$work"' EXIT
echo "uptime before: $(uptime)"
echo "binary $bin${OLD:+, OLD $OLD}; case $case $*"
one() {  # tag binary args...
  local tag=$1 b=$2; shift 2
  local load steal0 steal
  load=$(cut -d' ' -f1 /proc/loadavg)
  steal0=$(awk '/^cpu /{print $9}' /proc/stat)
  "$b" dem --case "$case" "$@" --json --quiet --out "$work/$tag.h5" > "$work/$tag.json"
  steal=$(( $(awk '/^cpu /{print $9}' /proc/stat) - steal0 ))
  python3 - "$work/$tag.json" "$tag" "$r" "$load" "$steal" "$(getconf CLK_TCK)" >> "$work/rows.txt" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
print(sys.argv[3], sys.argv[2], d["particle_steps_per_s"], d["particle_steps_per_cpu_s"],
      d.get("mean_threads", float("nan")), sys.argv[4], int(sys.argv[5]) / int(sys.argv[6]),
      d["wall_time"], d["cpu_time"], repr(d.get("wall_force_top", [0])[0]))
PY
  tail -1 "$work/rows.txt" | awk '{printf "round %s %-3s wall %.4e cpu %.4e /s  (cpu %.2f s, wall %.2f s)  threads %.2f  load %s  steal %.2f s  Ftop.x %s\n", $1, $2, $3, $4, $9, $8, $5, $6, $7, $10}'
}
for r in $(seq 1 "$rounds"); do
  one T1 "$bin" --threads 1 --set dem.thread_policy=fixed "$@"
  if (( r % 2 )); then order="S2 O2"; else order="O2 S2"; fi
  for tag in $order; do
    pass=owner; [ "$tag" = S2 ] && pass=slots
    one "$tag" "$bin" --threads 2 --set dem.thread_policy=fixed --set dem.force_pass=$pass "$@"
  done
  if [ -n "${OLD:-}" ]; then
    one OT1 "$OLD" --threads 1 --set dem.thread_policy=fixed "$@"
    one OT2 "$OLD" --threads 2 --set dem.thread_policy=fixed "$@"
  fi
done
python3 - "$work/rows.txt" <<'PY'
import sys, statistics
rows = [l.split() for l in open(sys.argv[1])]
wall = {(r[0], r[1]): float(r[2]) for r in rows}
bits = {r[9] for r in rows}
def show(name, s):
    s = sorted(s)
    print(f"{name}: min {s[0]:.3f} median {statistics.median(s):.3f} max {s[-1]:.3f}  (rounds: "
          + " ".join(f"{x:.2f}" for x in s) + ")")
rounds = sorted({k for k, _ in wall}, key=int)
for tag in ("S2", "O2"):
    show(f"{tag}/T1 wall speed-up", [wall[(k, tag)] / wall[(k, "T1")] for k in rounds])
show("O2/S2 wall", [wall[(k, "O2")] / wall[(k, "S2")] for k in rounds])
if any(t == "OT2" for _, t in wall):
    show("OT2/OT1 wall speed-up", [wall[(k, "OT2")] / wall[(k, "OT1")] for k in rounds])
    show("O2/OT2 wall", [wall[(k, "O2")] / wall[(k, "OT2")] for k in rounds])
print("final top-wall force x identical in every run:", len(bits) == 1)
PY
echo "uptime after: $(uptime)"
