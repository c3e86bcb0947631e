#!/usr/bin/env bash
# The diagnostics quoted in validation/baffle/continuum/NOTES.md: the period-mean IS on 8 / 16 / 32
# streamtubes at 16 RPM (density and size pairs), and the size points with the DEM's layer thickness
# instead of its shear rate (gamma_dot = omega L^2 / delta_DEM^2). Prints one line per run; ~4 min of CPU
# (32 streamtubes are most of it). Usage (from the repository root): validation/baffle/continuum/diagnostics.sh [BUILD_DIR]
set -euo pipefail
seg=$(realpath "${1:-build}/segflow")
here=$(cd "$(dirname "$0")" && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
echo "uptime: $(uptime)"
summary() {
  python3 -c 'import json,sys; j=json.load(sys.stdin); p=j["periodic"]; print("%s: IS period mean %.4f [%.4f, %.4f], %d revolutions, %d steps, delta0 %.2f mm" % (sys.argv[1], p["IS_period_mean"], p["IS_period_min"], p["IS_period_max"], p["periods"], j["solver"]["steps"], 1e3 * j["regime"]["delta0_m"]))' "$1"
}
dem_sets() {  # the DEM run's RPM, fill, angle and shear rate, as run_continuum.sh
  python3 - "$here/../$1.json" "${2:-}" <<'PY'
import json, re, sys
j = json.load(open(sys.argv[1]))
rpm = re.search(r"\nrpm = ([-0-9.eE+]+)", j["case_resolved_toml"]).group(1)
g = sys.argv[2] if sys.argv[2] else repr(j["layer_shear_rate"])
print("--set flow.rpm=%s --set geometry.fill=%r --set flow.dynamic_angle=%r --set flow.shear_rate=%s" % (rpm, j["fill"], j["dynamic_angle"], g))
PY
}
size="--set species2.d=0.00225 --set species2.rho=2500.0"
for n in ${TUBES:-8 16 32}; do  # TUBES="8 16" skips the expensive grid
  # shellcheck disable=SC2046
  "$seg" --case tumbler_baffle --quiet --json --no-plots $(dem_sets density_rpm16) --set numerics.cells_across=$n --out "$tmp/o.h5" | summary "density 16 RPM, $n tubes"
  # shellcheck disable=SC2046,SC2086
  "$seg" --case tumbler_baffle --quiet --json --no-plots $(dem_sets size_rpm16) $size --set numerics.cells_across=$n --out "$tmp/o.h5" | summary "size 16 RPM, $n tubes"
done
# The DEM's phase-mean centre thickness (kinematics_table.md) -> gamma_dot = omega L^2 / delta^2.
for spec in "size_rpm8 6.95e-3" "size_rpm16 7.52e-3" "size_rpm32 8.11e-3"; do
  set -- $spec
  g=$(python3 - "$here/../$1.json" "$2" <<'PY'
import json, math, re, sys
j = json.load(open(sys.argv[1])); d = float(sys.argv[2])
f = j["fill"]; lo, hi = 0.0, 2 * math.pi
for _ in range(200):
    m = 0.5 * (lo + hi)
    lo, hi = (m, hi) if (m - math.sin(m)) / (2 * math.pi) < f else (lo, m)
L = 0.03 * math.sin(0.5 * lo)
w = 2 * math.pi * float(re.search(r"\nrpm = ([-0-9.eE+]+)", j["case_resolved_toml"]).group(1)) / 60
print(w * L * L / (d * d))
PY
)
  # shellcheck disable=SC2046,SC2086
  "$seg" --case tumbler_baffle --quiet --json --no-plots $(dem_sets "$1" "$g") $size --out "$tmp/o.h5" | summary "$1 with the DEM's thickness (gamma_dot $g)"
done
