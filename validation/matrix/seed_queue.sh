#!/usr/bin/env bash
# The matrix's DEM stream (issue 12, session 8): runs the entries of a queue file one at a time
# through run_dem.sh (which commits each reference as it finishes). The file is re-read before
# every entry, so entries can be appended while the queue runs. Lines:
#   extend ID            continue seed 1's reference to its points.csv revolutions (run_dem.sh --extend)
#   seed N REVS ID       realisation N (dem_seedN/ID.json) of REVS revolutions from the mixed start
# '#' starts a comment. Entries whose output exists are skipped by run_dem.sh.
#   nice -n 10 validation/matrix/seed_queue.sh build/segflow validation/matrix/seed_queue.txt
set -uo pipefail
here=$(cd "$(dirname "$0")" && pwd)
exe=${1:?segflow binary}; queue=${2:?queue file}
i=0
while :; do
  i=$((i + 1))
  line=$(grep -v '^\s*#' "$queue" | grep -v '^\s*$' | sed -n "${i}p")
  [ -n "$line" ] || break
  set -- $line
  case $1 in
    extend) "$here/run_dem.sh" "$exe" --extend "$2" ;;
    seed) SEED=$2 REVS=$3 "$here/run_dem.sh" "$exe" "$4" ;;
    *) echo "seed_queue: $queue: bad line '$line' (allowed: 'extend ID', 'seed N REVS ID')" >&2 ;;
  esac
done
echo "$(date -u +%FT%TZ) queue done"
