#!/bin/bash
# The issue-14 sweep (16 RPM x 9 fill of cases/tumbler.toml, 2 jobs), A/B alternated (not a test):
#   A: --set numerics.t_steady=integrate (every point integrates in time for t_steady, the old sweep)
#   B: the sweep's default (numerics.t_steady = none: Newton only, each point from its neighbour)
# Prints CPU (user + sys) and wall of each run, min / median / max, uptime before and after, and
# the largest |IS_B - IS_A| over the 144 points.
# usage: validation/tumbler/bench_sweep.sh [path/to/segflow] [repeats]
set -euo pipefail
BIN=${1:-./build/segflow}
REPEATS=${2:-3}
CASE=$(dirname "$0")/../../cases/tumbler.toml
OUT=$(mktemp -d)
trap 'rm -rf "$OUT"' EXIT
uptime
for k in $(seq 1 "$REPEATS"); do
  for v in A B; do
    extra=()
    [ "$v" = A ] && extra=(--set numerics.t_steady=integrate)
    /usr/bin/time -f "%e %U %S" -o "$OUT/$v$k.time" "$BIN" sweep --case "$CASE" \
      --vary flow.rpm=2:18:16 --vary geometry.fill=0.1:0.9:9 --jobs 2 --quiet --no-plots \
      --out "$OUT/$v$k.csv" "${extra[@]}" > /dev/null
    echo "$v run $k: wall, user, sys (s): $(cat "$OUT/$v$k.time")"
  done
done
uptime
python3 - "$OUT" "$REPEATS" <<'PY'
import csv, sys
out, n = sys.argv[1], int(sys.argv[2])
def t(v, k):
    w, u, s = map(float, open(f"{out}/{v}{k}.time").read().split())
    return w, u + s
for v, label in (("A", "A t_steady=integrate"), ("B", "B default (none)")):
    ws = sorted(t(v, k)[0] for k in range(1, n + 1)); cs = sorted(t(v, k)[1] for k in range(1, n + 1))
    print(f"{label}: CPU {cs[0]:.2f} / {cs[n // 2]:.2f} / {cs[-1]:.2f} s, wall {ws[0]:.2f} / {ws[n // 2]:.2f} / {ws[-1]:.2f} s")
a = list(csv.DictReader(open(f"{out}/A1.csv"))); b = list(csv.DictReader(open(f"{out}/B1.csv")))
print("points", len(b), "ok", sum(r["ok"] == "1" for r in b), "steady", sum(r["steady_reached"] == "1" for r in b),
      "CVODE steps (B)", sum(int(r["steps"]) for r in b),
      "max |IS_B - IS_A|", max(abs(float(x["IS_steady"]) - float(y["IS_steady"])) for x, y in zip(a, b)))
PY
