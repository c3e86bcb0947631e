#!/usr/bin/env bash
# The f/f_crit span of issue 13 §1: RPM alone moves f/f_crit by < 2x in the rolling regime
# (gamma_dot ~ omega^0.64), so the density ratio and the size ratio are the second axis.
# Points planned with `segflow rank` on their conditions (validation/baffle/NOTES.md, "span"):
# rheology's f/f_crit 0.28-2.9 (density), 0.33-4.7 (size) at the points run; 16 and 32 RPM (a loaded machine: 8 RPM costs
# twice 16 RPM's CPU). Each run alone, one thread, nice 10,
# cases/tumbler_baffle_dem.toml (6 revolutions, phases from revolution 3).
# Usage (from the repository root): validation/baffle/run_span.sh [BUILD_DIR] [LABEL...]
# Writes validation/baffle/<label>_rpm<N>.json and _fields.csv as run_baffle.sh, then summarise.sh.
# (size_rpm16 was stored as size075_rpm16: the older 5-revolution size_rpm16.json is kept for the
# kinematics test.) Do not edit this script while it runs: bash reads it as it goes.
set -euo pipefail
build=${1:-build}
shift || true
seg=$(realpath "$build/segflow")
here=$(cd "$(dirname "$0")" && pwd)
# label -> "rpm|overrides". Size pairs keep 172 large particles (the d_ratio 0.75 run's), so the
# fill stays ~0.345; d_ratio 0.6 needs 968, more than the lattice holds (582): poured.
declare -A points=(
  [dens080_rpm32]="32|--set species2.rho=3125"
  [dens080_rpm8]="8|--set species2.rho=3125"
  [dens050_rpm16]="16|--set species2.rho=5000"
  [dens065_rpm16]="16|--set species2.rho=3846"  # rheology's f/f_crit ~1.2: between the 0.5 pair's 0.73 and 0.8's 2.9
  [dens016_rpm16]="16|--set material.rho=1300"
  [dens016_rpm32]="32|--set material.rho=1300"
  [size090_rpm32]="32|--set species2.rho=2500 --set species2.d_ratio=0.9 --set tumbler.particles=408"
  [size090_rpm16]="16|--set species2.rho=2500 --set species2.d_ratio=0.9 --set tumbler.particles=408"
  [size060_rpm32]="32|--set species2.rho=2500 --set species2.d_ratio=0.6 --set tumbler.particles=968 --set tumbler.filling=poured"
  [size090_rpm8]="8|--set species2.rho=2500 --set species2.d_ratio=0.9 --set tumbler.particles=408"
  [size060_rpm16]="16|--set species2.rho=2500 --set species2.d_ratio=0.6 --set tumbler.particles=968 --set tumbler.filling=poured"
  # the size pair's 16 RPM point again with 6 revolutions (the stored 5-revolution run was still rising);
  # its JSON is kept as size075_rpm16 (the older size_rpm16 stays, as the kinematics test reads it)
  [size_rpm16]="16|--set species2.rho=2500 --set species2.d_ratio=0.75 --set tumbler.particles=580"
  # the same again for 12 revolutions (phases from 3): the size pair's IS at 16 RPM still rises after 6
  [size075long_rpm16]="16|--set species2.rho=2500 --set species2.d_ratio=0.75 --set tumbler.particles=580 --set tumbler.revolutions=12"
  # the same size drum without its baffle: does the DEM's fall of IS with RPM come from the baffle?
  [sizenobaffle_rpm32]="32|--set species2.rho=2500 --set species2.d_ratio=0.75 --set tumbler.particles=580 --set tumbler.baffle=false"
  [sizenobaffle_rpm8]="8|--set species2.rho=2500 --set species2.d_ratio=0.75 --set tumbler.particles=580 --set tumbler.baffle=false"
)
labels=("$@")
[ ${#labels[@]} -gt 0 ] || labels=(dens080_rpm32 size090_rpm32 sizenobaffle_rpm32 dens016_rpm16 size060_rpm16 dens050_rpm16 size_rpm16
                                  dens016_rpm32 size090_rpm16 size060_rpm32 size075long_rpm16 dens065_rpm16 sizenobaffle_rpm8)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
for label in "${labels[@]}"; do
  [ -n "${points[$label]:-}" ] || { echo "run_span.sh: unknown point '$label' (allowed: ${!points[*]})" >&2; exit 2; }
  rpm=${points[$label]%%|*}
  sets=${points[$label]#*|}
  out="$here/$label.json"
  echo "uptime: $(uptime)"
  # shellcheck disable=SC2086
  /usr/bin/time -f "$label: wall %e s, cpu %U s" nice -n 10 "$seg" dem --case tumbler_baffle_dem $sets \
    --set tumbler.rpm="$rpm" --threads 1 --quiet --json --out "$tmp/run.h5" > "$out.part" 2> "$tmp/err" \
    || { cat "$tmp/err"; exit 1; }
  grep -v "warning" "$tmp/err" || true
  mv "$out.part" "$out"
  "$here/fields_csv.sh" "$tmp/run.h5" "$here/${label}_fields.csv"
done
"$here/summarise.sh"
