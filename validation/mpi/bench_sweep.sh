#!/usr/bin/env bash
# Points per second of `segflow sweep` against MPI ranks (1 and 2) on this machine, A B A B ...
# alternation, wall and CPU time (user+sys of mpirun and its ranks), min/median/max of the runs,
# and `uptime` before and after (the machine is shared); writes validation/mpi/bench_sweep.csv, which
# bench_plot draws (build/validation/mpi/bench_plot validation/mpi/bench_sweep.csv validation/mpi/bench_sweep).
# Usage:
#   validation/mpi/bench_sweep.sh [BUILD_DIR] [REPEATS]
set -euo pipefail
build=${1:-build}
reps=${2:-3}
seg=$(realpath "$build/segflow")
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
# 16 tumbler points whose costs differ (fill and RPM change the layer Peclet number).
grid="--case tumbler --model rheology --vary flow.rpm=6:18:4 --vary geometry.fill=0.3,0.4,0.5,0.6"
points=16
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
echo "uptime before: $(uptime)"
for r in $(seq 1 "$reps"); do
  for ranks in 1 2; do
    /usr/bin/time -f "%e %U %S" -o "$tmp/t" mpirun -n "$ranks" --oversubscribe "$seg" sweep $grid --quiet --no-plots \
      --out "$tmp/n$ranks.csv" > /dev/null
    read -r wall user sys < "$tmp/t"
    echo "run $r ranks $ranks wall_s $wall cpu_s $(echo "$user + $sys" | bc) points_per_s $(echo "scale=3; $points / $wall" | bc)"
  done
done | tee "$tmp/log"
echo "uptime after: $(uptime)"
# The summary the figure is drawn from (bench_plot.cpp): per rank count, wall min/median/max and CPU range.
here=$(cd "$(dirname "$0")" && pwd)
{
  echo "ranks,points,wall_min_s,wall_median_s,wall_max_s,cpu_min_s,cpu_max_s,runs,load_before,load_after"
  for ranks in 1 2; do
    grep " ranks $ranks " "$tmp/log" | awk -v n="$ranks" -v p="$points" '{w[NR]=$6; c[NR]=$8} END {
      asort(w); asort(c); printf "%d,%d,%.1f,%.1f,%.1f,%.1f,%.1f,%d,,\n", n, p, w[1], w[int((NR+1)/2)], w[NR], c[1], c[NR], NR}'
  done
} > "$here/bench_sweep.csv"
for ranks in 1 2; do
  grep " ranks $ranks " "$tmp/log" | awk '{print $6}' | sort -g | awk -v n="$ranks" -v p="$points" \
    '{a[NR]=$1} END {printf "ranks %d: wall min %.2f median %.2f max %.2f s -> %.3f points/s (median)\n", n, a[1], a[int((NR+1)/2)], a[NR], p/a[int((NR+1)/2)]}'
done
# The serial CSV and the 2-rank one agree (all columns but the wall_s timing).
cols=$(head -1 "$tmp/n1.csv" | tr ',' '\n' | grep -n '^wall_s$' | cut -d: -f1)
diff <(cut -d, -f"1-$((cols - 1)),$((cols + 1))-" "$tmp/n1.csv") <(cut -d, -f"1-$((cols - 1)),$((cols + 1))-" "$tmp/n2.csv") \
  && echo "1-rank and 2-rank CSVs identical (except wall_s)"
