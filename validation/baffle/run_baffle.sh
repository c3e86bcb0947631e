#!/usr/bin/env bash
# The DEM baffled drum's RPM series (issue 13 §1): cases/tumbler_baffle_dem.toml at 4, 8, 16 and
# 32 RPM for one density mixture (3 mm glass / 3 mm steel) and one size mixture (3 mm glass over
# 2.25 mm glass; 580 particles, as many as the scene's loose filling lattice holds in this drum, so
# the fill is ~1/3, not 1/2), each run alone on one thread, nice 10.
# Usage (from the repository root):  [RPMS="8 16 32"] [REVS=4] validation/baffle/run_baffle.sh [BUILD_DIR] [MIXTURE...]
# Writes validation/baffle/<mixture>_rpm<N>.json (the scene's JSON summary: phase averages under
# "phase", with the per-phase surface, layer thickness and flux profiles), <mixture>_rpm<N>_fields.csv
# (the phase-averaged solid fraction and velocity field, fields_csv.sh), then validation/baffle/baffle_series.csv (one row per run) and baffle_rank.csv (the
# period-averaged IS with its conditions, in the CSV form `segflow rank` reads).
set -euo pipefail
build=${1:-build}
shift || true
mixtures=("$@")
[ ${#mixtures[@]} -gt 0 ] || mixtures=(density size)
seg=$(realpath "$build/segflow")
here=$(cd "$(dirname "$0")" && pwd)
read -r -a rpms <<< "${RPMS:-4 8 16 32}"  # RPMS="8 16" runs a subset
revs=${REVS:-}                             # REVS=4 overrides tumbler.revolutions
declare -A mix_sets=(
  [density]=""
  [size]="--set species2.rho=2500 --set species2.d_ratio=0.75 --set tumbler.particles=580"
)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
echo "uptime: $(uptime)"
for mix in "${mixtures[@]}"; do
  for rpm in "${rpms[@]}"; do
    out="$here/${mix}_rpm${rpm}.json"
    # shellcheck disable=SC2086
    /usr/bin/time -f "$mix $rpm RPM: wall %e s, cpu %U s" nice -n 10 "$seg" dem --case tumbler_baffle_dem \
      ${mix_sets[$mix]} ${revs:+--set tumbler.revolutions=$revs} --set tumbler.rpm="$rpm" --threads 1 --quiet --json --out "$tmp/run.h5" > "$out.part" 2> "$tmp/err" \
      || { cat "$tmp/err"; exit 1; }
    grep -v "warning" "$tmp/err" || true
    mv "$out.part" "$out"
    "$here/fields_csv.sh" "$tmp/run.h5" "$here/${mix}_rpm${rpm}_fields.csv"
  done
done
"$here/summarise.sh"
