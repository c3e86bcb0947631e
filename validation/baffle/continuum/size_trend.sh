#!/usr/bin/env bash
# Why the continuum misses the size pair's fall of IS with RPM (issue 13 §2, brief item 4): the
# continuum baffled drum at the DEM size points (run_continuum.sh's inputs) with the size closure's
# prefactor closure.A scaled, so that the segregation-to-diffusion ratio each DEM point needs can be
# read off (size_trend.py). Writes size_trend/<run>_A<value>.json, then size_trend.md.
# Usage (from the repository root): [A_VALUES="..."] [RUNS="..."] validation/baffle/continuum/size_trend.sh [BUILD_DIR]
set -euo pipefail
build=${1:-build}
seg=$(realpath "$build/segflow")
here=$(cd "$(dirname "$0")" && pwd)
dem=$(dirname "$here")
read -r -a avals <<< "${A_VALUES:-0.843139613892211 0.5 0.3 0.15}"   # dem-fit A, then smaller
read -r -a runs <<< "${RUNS:-size_rpm8 size_rpm16 size_rpm32}"
mkdir -p "$here/size_trend"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
echo "uptime: $(uptime)"
for run in "${runs[@]}"; do
  read -r rpm fill theta gdot rho1 rho2 d1 d2 < <(python3 "$here/dem_conditions.py" "$dem/$run.json")
  for A in "${avals[@]}"; do
    out="$here/size_trend/${run}_A$A.json"
    [ -s "$out" ] && continue
    /usr/bin/time -f "$run A=$A: wall %e s, cpu %U s" nice -n 10 "$seg" --case tumbler_baffle --quiet --json --no-plots \
      --set flow.rpm="$rpm" --set geometry.fill="$fill" --set flow.dynamic_angle="$theta" --set flow.shear_rate="$gdot" \
      --set species1.rho="$rho1" --set species2.rho="$rho2" --set species1.d="$d1" --set species2.d="$d2" \
      --set closure.A="$A" --out "$tmp/run.h5" > "$out.part"
    mv "$out.part" "$out"
  done
done
python3 "$here/size_trend.py"
