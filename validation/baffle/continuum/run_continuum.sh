#!/usr/bin/env bash
# The continuum baffled drum at every DEM point of validation/baffle (issue 13 §2): cases/tumbler_baffle.toml
# with each DEM run's RPM, fill, dynamic angle and measured layer shear rate (the layer's kinematic
# inputs; the baffle's effect is the model's) and materials (densities and diameters of the DEM's
# two species). RUNS="dens080_rpm32 ..." runs a subset. Writes validation/baffle/continuum/<run>.json (the run's JSON
# summary) and then compare.md / compare.csv (compare.py) against the DEM's period-mean IS.
# With BAFFLE=0 the same drum without its baffle (geometry tumbler, steady state by Newton) is run
# instead, into <run>_nobaffle.json: what the baffle itself changes.
# Usage (from the repository root): [BAFFLE=0] validation/baffle/continuum/run_continuum.sh [BUILD_DIR] [--set KEY=VALUE ...]
set -euo pipefail
build=${1:-build}
shift || true
extra=("$@")
seg=$(realpath "$build/segflow")
here=$(cd "$(dirname "$0")" && pwd)
dem=$(dirname "$here")
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
case_arg=tumbler_baffle
suffix=
if [ "${BAFFLE:-1}" = 0 ]; then  # the unbaffled tumbler: the same case less its baffle keys
  src=$(realpath "$here/../../../cases/tumbler_baffle.toml")
  grep -v -E '^(baffle_length|baffle_angle|periodic_tol|phase_bins) ' "$src" | sed 's/^kind = "tumbler_baffle"/kind = "tumbler"/' > "$tmp/tumbler_nobaffle.toml"
  case_arg=$tmp/tumbler_nobaffle.toml
  suffix=_nobaffle
fi
echo "uptime: $(uptime)"
runs=("$dem"/*_rpm[0-9]*.json)
if [ -n "${RUNS:-}" ]; then read -r -a names <<< "$RUNS"; runs=(); for r in "${names[@]}"; do runs+=("$dem/$r.json"); done; fi
for f in "${runs[@]}"; do
  run=$(basename "$f" .json)
  # The DEM run's conditions and materials (species 1 = [material]/[particle], species 2 = [species2]).
  read -r rpm fill theta gdot rho1 rho2 d1 d2 < <(python3 "$here/dem_conditions.py" "$f")
  mix=(--set species1.rho="$rho1" --set species2.rho="$rho2" --set species1.d="$d1" --set species2.d="$d2")
  /usr/bin/time -f "$run$suffix: wall %e s, cpu %U s" nice -n 10 "$seg" --case "$case_arg" --quiet --json --no-plots \
    --set flow.rpm="$rpm" --set geometry.fill="$fill" --set flow.dynamic_angle="$theta" --set flow.shear_rate="$gdot" \
    "${mix[@]}" "${extra[@]}" --out "$tmp/$run.h5" > "$here/$run$suffix.json.part"
  mv "$here/$run$suffix.json.part" "$here/$run$suffix.json"
done
python3 "$here/compare.py"
