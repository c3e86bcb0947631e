#!/usr/bin/env bash
# Per-phase work of the DEM step at 1 and 2 threads (issue 15: what keeps two threads below 1.7x).
#   bash validation/dem/bench_phases.sh BINARY [steps=2000] [case=shear_box_bench_dem] [--set k=v ...]
# Runs the case with SEGFLOW_DEM_PROFILE=1 (dem/phase_profile.hpp) at --threads 1 and 2 (fixed
# policy) and prints, per step: parallel regions and barriers; the master's CPU time in serial
# code; each thread's CPU time in each parallel loop up to its own end (barrier waits excluded);
# per force pass and thread: listed pairs, touching pairs, slots summed after the barrier,
# particles finished. Then the Amdahl terms against the 1-thread run:
#   serial  = serial CPU of the 2-thread run / T1      (T1 = all phases of the 1-thread run)
#   imbal   = sum over loops of (max - mean thread work) / T1
#   extra   = (all work of the 2-thread run - T1) / T1  (work the threaded path adds)
#   bound   = T1 / (serial + sum over loops of the max thread work): the speed-up if barriers and
#             forks were free.
# Thread CPU time does not count time a thread spends descheduled, so these fractions hold up on
# a loaded machine (cache refills after a time slice inflate every phase alike); the counts do not
# depend on the load at all. They are not a speed-up measurement: bench_threads.sh is.
set -euo pipefail
bin=$1; steps=${2:-2000}; case=${3:-shear_box_bench_dem}; shift $(( $# < 3 ? $# : 3 ))
work=$(mktemp -d /tmp/segflow-phases.XXXXXX)
trap 'rm -rf "$work"' EXIT
echo "uptime: $(uptime)"
for t in 1 2; do
  SEGFLOW_DEM_PROFILE=1 "$bin" dem --case "$case" --threads "$t" --set dem.thread_policy=fixed \
    --set shear_box.steps="$steps" --json --quiet --out "$work/t$t.h5" "$@" > "$work/t$t.json"
done
python3 - "$work/t1.json" "$work/t2.json" <<'PY'
import json, sys
runs = [json.load(open(f)) for f in sys.argv[1:]]
def tot(p):
    return sum(p["serial_cpu"].values()) + sum(sum(w) for w in p["work_cpu"].values())
T1 = tot(runs[0]["profile"])
for d in runs:
    p = d["profile"]; T = d["threads"]; st = p["steps"]; passes = st  # one force pass per step
    print(f"\n== {T} thread(s): {st} steps, {p['rebuilds']} rebuilds, "
          f"{p['regions'] / st:.3f} parallel regions and {p['barriers'] / st:.3f} barriers per step, "
          f"wall {d['wall_time']:.2f} s, cpu {d['cpu_time']:.2f} s")
    print("   serial (master), us/step: " + ", ".join(f"{k} {1e6 * v / st:.1f}" for k, v in p["serial_cpu"].items()))
    S = sum(p["serial_cpu"].values()); crit = S; imb = 0.0; allw = S
    for k, w in p["work_cpu"].items():
        w = w[:T]
        if max(w) == 0: continue
        mean = sum(w) / T
        crit += max(w); imb += max(w) - mean; allw += sum(w)
        print(f"   {k:15s} us/step per thread: " + " ".join(f"{1e6 * x / st:8.1f}" for x in w) +
              (f"   max/mean {max(w) / mean:.3f}" if T > 1 else ""))
    for k in ("pairs", "touching", "slots", "particles"):
        c = [x / passes for x in p[k][:T]]
        if max(c) == 0: continue
        m = sum(c) / T
        print(f"   {k:10s} per pass per thread: " + " ".join(f"{x:9.1f}" for x in c) +
              (f"   max/mean {max(c) / m:.3f}" if T > 1 else ""))
    print(f"   phases {1e6 * allw / st:.1f} us/step of CPU; T1 {1e6 * T1 / runs[0]['profile']['steps']:.1f}")
    if T > 1:
        s1 = T1 / runs[0]["profile"]["steps"]; n = 1.0 / st
        print(f"   serial {S * n / s1:.3f}  imbal {imb * n / s1:.3f}  extra {(allw * n - s1) / s1:+.3f}  "
              f"bound {s1 / (crit * n):.2f}x")
PY
