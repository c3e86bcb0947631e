#!/usr/bin/env bash
# Second speed benchmark and physics-parity check against LAMMPS: the constant-pressure shear cell
# (issue 15): ~1266 spheres, d = 9 mm +- 10 %, E = 1e7 Pa, dt = 2e-5 s, lid at 1000 Pa, damped Hertz
# (hertz_damped, e = 0.7) + Walton-Braun (= LAMMPS mindlin/force) friction, mu = 0.4, no intruders.
# The same scene runs in segflow and, exported by `segflow dem export --format lammps`, in LAMMPS
# (one serial process); `segflow dem measure` reads LAMMPS' dump with the scene's own probes.
#   bash validation/dem/bench_shear_cell.sh [segflow] [mode] [wall speeds...]
#   mode = speed  : A B A B timing (3 x each code) at the first wall speed (default 8.8 m/s, I ~ 0.5)
#   mode = parity : one run of each code per wall speed (default 0.88 3.5 8.8 m/s: I ~ 0.05, 0.2, 0.5),
#                   the table mu_eff / phi / z / I with standard errors
# LMP_SKIN=metres overrides LAMMPS' skin in speed mode (to give LAMMPS its own best skin).
# Speed is whole-process CPU time (user + sys) for the same run (same atoms, same steps) in both;
# in speed mode LAMMPS writes no dump (segflow still samples its probes in-process).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
seg=$(realpath "${1:-$root/build/segflow}")
mode=${2:-speed}
shift $(( $# > 2 ? 2 : $# ))
speeds=("$@")
[ ${#speeds[@]} -gt 0 ] || { [ "$mode" = speed ] && speeds=(8.8) || speeds=(0.88 3.5 8.8); }
command -v lmp >/dev/null || { echo "needs LAMMPS (Debian package lammps)" >&2; exit 2; }
work=$(mktemp -d /tmp/segflow-cell.XXXXXX)
trap 'rm -rf "$work"' EXIT
base=(--set 'dem.normal_law="hertz_damped"' --set contact.restitution=0.7 --set material.E=1e7
      --set material.yield_stress=0 --set material.mu=0.4 --set stiffness.factor=1 --set dem.dt=2e-5
      --set shear.pressure=1000 --set intruder.count=0 --set shear.depth=20 --set shear.strain=12
      --set shear.settle_strain=4 --set shear.compress_strain=2)
cpu_of() { awk '{print $1 + $2}' "$1"; }
jget() { python3 -c "import json,sys; d=json.load(open(sys.argv[1])); print(d.get(sys.argv[2], 'nan'))" "$@"; }
skin_of() { python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['neighbour']['skin_final'])" "$1"; }

run_pair() {  # $1 = wall speed, $2 = tag; leaves $work/$2.{seg,lmp}.{json,cpu}
  local U=$1 t=$2 sets=("${base[@]}" --set shear.wall_velocity="$1")
  /usr/bin/time -f "%U %S" -o "$work/$t.seg.cpu" "$seg" dem --case shear_cell_dem "${sets[@]}" --threads 1 \
    --quiet --json --out "$work/$t.h5" > "$work/$t.seg.json"
  rm -rf "$work/$t.d"; mkdir -p "$work/$t.d"
  "$seg" dem export --format lammps shear_cell_dem "$work/$t.d" "${sets[@]}" > /dev/null
  # Timing compares the dynamics: LAMMPS' text dump (~17 % of its loop) is only for parity.
  # LAMMPS gets the skin segflow's adaptive skin ended with (a thicker skin helps LAMMPS too).
  if [ "$mode" = speed ]; then
    sed -i '/^dump/d' "$work/$t.d/in.segflow"
    sed -i "s/^neighbor .* bin/neighbor ${LMP_SKIN:-$(skin_of "$work/$t.seg.json")} bin/" "$work/$t.d/in.segflow"
  fi
  (cd "$work/$t.d" && OMP_NUM_THREADS=1 /usr/bin/time -f "%U %S" -o "$work/$t.lmp.cpu" \
    lmp -in in.segflow -log log.lammps -screen none)
  if [ "$mode" = parity ]; then
    "$seg" dem measure --lammps-dump "$work/$t.d/dump.segflow" --case shear_cell_dem "${sets[@]}" --json \
      --out "$work/$t.m.h5" > "$work/$t.lmp.json"
  fi
}

echo "segflow $("$seg" --version 2>/dev/null | head -1), LAMMPS $(lmp -h 2>/dev/null | grep -m1 -o 'Large-scale.*20[0-9]*' || echo '?')"
echo "load before: $(cut -d' ' -f1-3 /proc/loadavg) on $(nproc) cores"
if [ "$mode" = speed ]; then
  for r in 1 2 3; do
    run_pair "${speeds[0]}" "r$r"
    n=$(jget "$work/r$r.seg.json" particles); s=$(jget "$work/r$r.seg.json" steps)
    cs=$(cpu_of "$work/r$r.seg.cpu"); cl=$(cpu_of "$work/r$r.lmp.cpu")
    sk=$(skin_of "$work/r$r.seg.json")
    python3 -c "n,s,cs,cl=$n,$s,$cs,$cl; print(f'run $r: {n} atoms x {s} steps, skin $sk m (LAMMPS ${LMP_SKIN:-same}); segflow {cs:.2f} s CPU = {n*s/cs:.3e} /CPU-s, LAMMPS {cl:.2f} s = {n*s/cl:.3e} /CPU-s, ratio {cl/cs:.2f}')"
  done
else
  printf "%-6s %-9s %-22s %-22s %-8s %s\n" U quantity segflow LAMMPS "diff %" "diff/SE"
  for U in "${speeds[@]}"; do
    run_pair "$U" "u$U"
    python3 - "$work/u$U.seg.json" "$work/u$U.lmp.json" "$U" "$(cpu_of "$work/u$U.seg.cpu")" "$(cpu_of "$work/u$U.lmp.cpu")" <<'PY'
import json, math, sys
a, b = json.load(open(sys.argv[1])), json.load(open(sys.argv[2]))
U, cs, cl = sys.argv[3], float(sys.argv[4]), float(sys.argv[5])
for k in ("inertia_number", "mu_eff", "phi", "z", "shear_rate", "pressure"):
    x, sx, y, sy = a.get(k), a.get(k + "_se", 0) or 0, b.get(k), b.get(k + "_se", 0) or 0
    if x is None or y is None:
        continue
    se = math.hypot(sx, sy)
    print(f"{U:<6} {k:<9} {x:.5g} +- {sx:.2g}".ljust(40) + f" {y:.5g} +- {sy:.2g}".ljust(23)
          + f" {100 * (y - x) / x:+7.2f}  {((y - x) / se if se > 0 else float('nan')):+.1f}")
print(f"{U:<6} cpu_s     segflow {cs:.1f}  LAMMPS {cl:.1f}  ratio {cl / cs:.2f}")
PY
  done
fi
echo "load after: $(cut -d' ' -f1-3 /proc/loadavg)"
