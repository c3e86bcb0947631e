#!/bin/bash
# Speed-accuracy trade of the tumbler main job (issue 4 benchmark; not a test).
# Runs the default case (cases/tumbler.toml: 56 x 28 streamtube cells, rheology) at 0.5x, 1x, 2x and
# 4x the layer resolution to its steady state (CVODE warm-up of one revolution + KINSOL Newton)
# and prints wall time, the ratio of wall time to the 1x run made in the same session, steps,
# Newton iterations, the steady IS and its distance to the finest run.
# usage: validation/tumbler/bench.sh [path/to/segflow] [model] [factors...]
set -euo pipefail
BIN=${1:-./build/segflow}
MODEL=${2:-rheology}
shift $(( $# > 2 ? 2 : $# ))
FACTORS=${*:-0.5 1 2 4}
CASE=$(dirname "$0")/../../cases/tumbler.toml
OUT=$(mktemp -d)
trap 'rm -rf "$OUT"' EXIT
for f in $FACTORS; do
  nx=$(python3 -c "print(int(round(56 * $f)))"); ny=$(python3 -c "print(int(round(28 * $f)))")
  start=$(date +%s.%N)
  "$BIN" --case "$CASE" --model "$MODEL" --quiet --no-plots --json --out "$OUT/r$f.h5" \
    --set numerics.cells_along=$nx --set numerics.cells_across=$ny > "$OUT/r$f.json"
  end=$(date +%s.%N)
  python3 -c "import json; j=json.load(open('$OUT/r$f.json')); j['bench']={'factor':$f,'nx':$nx,'ny':$ny,'wall_total_s':$end-$start}; json.dump(j, open('$OUT/r$f.json','w'))"
done
python3 - "$OUT" $FACTORS <<'PY'
import json, sys
out, factors = sys.argv[1], sys.argv[2:]
runs = [json.load(open(f"{out}/r{f}.json")) for f in factors]
base = next((r for r in runs if r['bench']['factor'] == 1), runs[0])
finest = runs[-1]
print(f"{'factor':<7}{'cells':<10}{'wall_s':<9}{'x 1x':<7}{'steps':<7}{'newton':<8}{'IS_steady':<12}{'vs finest':<11}path")
for r in runs:
    b, n = r['bench'], r.get('newton', {})
    d = (r['IS_steady'] - finest['IS_steady']) / finest['IS_steady']
    print(f"{b['factor']:<7}{str(b['nx'])+'x'+str(b['ny']):<10}{b['wall_total_s']:<9.2f}"
          f"{b['wall_total_s']/base['bench']['wall_total_s']:<7.2f}{r['solver']['steps']:<7}{str(n.get('iters')):<8}"
          f"{r['IS_steady']:<12.6f}{100*d:<+10.2f}% {r['path'][:60]}")
PY
