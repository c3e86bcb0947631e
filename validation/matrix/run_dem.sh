#!/usr/bin/env bash
# Regenerates the DEM references of the regression matrix (issue 12 §2), one point at a time on
# one thread, in the order of points.csv, and commits each reference as it finishes. A validation
# run, not CI: ~1 h of one core at the time of writing (each reference records its CPU time).
#   nice -n 10 validation/matrix/run_dem.sh [build/segflow] [--force] [--extend] [--no-commit] [ID ...]
# Skips points whose validation/matrix/dem/ID.json exists unless --force. points.csv is re-read
# before every point, so a point's row can be edited while the queue runs.
# --extend: a point whose stored reference has fewer revolutions than its points.csv row continues
# from its checkpoint ($MATRIX_WORK/ID.ckpt.h5, --restart; the record of the first revolutions is
# in the checkpoint, so the new reference holds the whole series) and records both runs' provenance
# and their summed CPU time; without a checkpoint it reruns from the start.
# The binary is copied into $MATRIX_WORK first, so a rebuild while the queue runs changes nothing.
# Needs h5dump (Debian hdf5-tools) for validation/tumbler_dem/make_reference.py.
# SEED=N (N != 1): another realisation of each point, `--set tumbler.seed=N`, stored in
# dem_seedN/ (work files $MATRIX_WORK/ID.sN.*) at the point's points.csv step; REVS=R overrides the
# revolution count (the extra seeds run 8: the late window is then revolutions 5.3-8, all past the
# stored runs' MSER plateau starts of 0.7-4.5 revolutions). make_table.py averages the realisations.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
exe=$root/build/segflow
force=0; commit=1; extend=0; only=()
for a in "$@"; do
  case $a in
    --force) force=1 ;;
    --no-commit) commit=0 ;;
    --extend) extend=1 ;;
    */segflow) exe=$(readlink -f "$a") ;;
    *) only+=("$a") ;;
  esac
done
work=${MATRIX_WORK:-/tmp/segflow_matrix_dem}
seed=${SEED:-1}
dem=dem; tag=""
if [ "$seed" != 1 ]; then dem=dem_seed$seed; tag=.s$seed; fi
mkdir -p "$work" "$here/$dem"
sha=$(git -C "$root" rev-parse HEAD)
cp "$exe" "$work/segflow.${sha:0:12}"
exe=$work/segflow.${sha:0:12}
ids=$(tail -n +2 "$here/points.csv" | cut -d, -f1)
for id in $ids; do
  if [ ${#only[@]} -gt 0 ] && [[ ! " ${only[*]} " =~ " $id " ]]; then continue; fi
  out=$here/$dem/$id.json
  row=$(grep "^$id," "$here/points.csv")
  IFS=, read -r _ _ rpm _ n x r rho1 rho2 revs dt _ filling _ <<<"$row"
  revs=${REVS:-$revs}
  restart=()
  if [ -e "$out" ] && [ $force = 0 ]; then
    [ $extend = 1 ] || continue
    have=$(python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['dem_summary']['revolutions'])" "$out")
    python3 -c "import sys; sys.exit(0 if float(sys.argv[1]) < float(sys.argv[2]) - 1e-6 else 1)" "$have" "$revs" || continue
    if [ -e "$work/$id$tag.ckpt.h5" ]; then
      cp "$work/$id$tag.ckpt.h5" "$work/$id$tag.prev.ckpt.h5"
      cp "$out" "$work/$id$tag.prev.json"
      restart=(--restart "$work/$id$tag.prev.ckpt.h5")
    fi
  fi
  sets=(--set tumbler.rpm=$rpm --set tumbler.particles=$n --set tumbler.species2_fraction=$x
        --set species2.d_ratio=$r --set material.rho=$rho1 --set species2.rho=$rho2
        --set tumbler.revolutions=$revs --set dem.dt=$dt --set tumbler.filling="${filling:-lattice}" --set tumbler.seed=$seed)
  cmd="OMP_NUM_THREADS=1 segflow dem --case cases/matrix_dem.toml --json --threads 1 --quiet ${sets[*]} --out $id$tag.h5"
  [ ${#restart[@]} = 0 ] || cmd="$cmd --restart $id$tag.ckpt.h5 (the checkpoint of the run in continued_from)"
  echo "$(date -u +%FT%TZ) start $id: $cmd"
  start=$(date -u +%FT%TZ)
  if ! ( cd "$root" && OMP_NUM_THREADS=1 /usr/bin/time -f "%U %S" -o "$work/$id$tag.time" \
      "$exe" dem --case cases/matrix_dem.toml --json --threads 1 --quiet "${sets[@]}" "${restart[@]}" \
      --out "$work/$id$tag.h5" --checkpoint "$work/$id$tag.ckpt.h5" > "$work/$id$tag.json" 2> "$work/$id$tag.err" ); then
    echo "$(date -u +%FT%TZ) FAILED $id: $(tail -1 "$work/$id$tag.err")"
    continue
  fi
  end=$(date -u +%FT%TZ)
  cpu=$(awk '{print $1 + $2}' "$work/$id$tag.time")
  python3 "$root/validation/tumbler_dem/make_reference.py" --json "$work/$id$tag.json" --h5 "$work/$id$tag.h5" \
      --command "$cmd" --commit "$sha" --start "$start" --end "$end" \
      --cpu-seconds "$cpu" --case-file cases/matrix_dem.toml --out "$out.tmp"
  if [ ${#restart[@]} != 0 ]; then  # the continuation: both runs' provenance, CPU summed
    python3 - "$out.tmp" "$work/$id$tag.prev.json" <<'PY'
import json, sys
new, old = (json.load(open(p)) for p in sys.argv[1:3])
pv = new["provenance"]
pv["continued_from"] = old["provenance"]
pv["cpu_time_s_this_run"] = pv["cpu_time_s"]
pv["cpu_time_s"] = pv["cpu_time_s"] + old["provenance"]["cpu_time_s"]
json.dump(new, open(sys.argv[1], "w"), indent=1)
open(sys.argv[1], "a").write("\n")
PY
    cpu=$(python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['provenance']['cpu_time_s'])" "$out.tmp")
  fi
  mv "$out.tmp" "$out"
  python3 "$here/late_window.py" --dir "$dem" "$id"   # dem/ID.steady.json: the last two revolutions (the matrix's DEM IS)
  echo "$(date -u +%FT%TZ) done $id: cpu $cpu s"
  if [ $commit = 1 ]; then
    for try in 1 2 3 4 5 6; do
      # the lock: the clone's owner takes it while rebasing, so a commit never lands mid-rebase
      if flock "$root/.git/matrix_dem.lock" sh -c 'git -C "$1" add "$2" "$3" && git -C "$1" commit -q -m "$4" -- "$2" "$3"' \
          _ "$root" "$out" "${out%.json}.steady.json" "matrix DEM reference $id seed $seed (cpu $cpu s)"; then break; fi
      sleep 10
    done
  fi
done
