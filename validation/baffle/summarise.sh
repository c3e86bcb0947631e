#!/usr/bin/env bash
# Tables of the stored baffled-drum runs (validation/baffle/*_rpm*.json): baffle_series.csv and
# baffle_rank.csv (input of `segflow rank`). Usage: validation/baffle/summarise.sh
# IS_from_rev3: the period-mean IS over revolutions 4 on (t >= 3 T; the mixed start's rise takes 2-3
# revolutions). Runs with tumbler.layer_from_revolution >= 3 give it as their phase average; for the
# earlier runs (phases from revolution 1) it is the mean of their per-revolution IS from the 4th on
# (each revolution weighs every phase bin equally, 4 samples each): source "revolution_means".
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
shopt -s nullglob
runs=("$here"/*_rpm[0-9]*.json)
[ ${#runs[@]} -gt 0 ] || { echo "no runs in $here" >&2; exit 1; }
jq_is3='def lfr: (.case_resolved_toml | capture("\nlayer_from_revolution = (?<v>[-0-9.eE+]+)").v | tonumber);
  def is3: if lfr >= 3 then .phase.IS_period_mean else (.IS_per_revolution[3:] | add / length) end;
  def is3src: if lfr >= 3 then "phase_average" else "revolution_means" end;'
# f = sqrt(omega gamma_dot) / (2 pi) (thesis Eq. 3-2) with the measured layer shear rate.
{
  echo "mixture,rpm,froude,fill,IS_period_mean,IS_period_min,IS_period_max,IS_from_rev3,IS_from_rev3_source,IS_steady,IS_steady_se,IS_random_mixing,dynamic_angle_deg,layer_thickness_m,layer_shear_rate_1_s,f_hz,cut_phases,revolutions,wall_time_s"
  for j in "${runs[@]}"; do
    b=$(basename "$j" .json)
    jq -r --arg mix "${b%_rpm*}" --arg rpm "${b##*_rpm}" "$jq_is3"'
      [$mix, ($rpm|tonumber), .froude, .fill, .phase.IS_period_mean, .phase.IS_period_min, .phase.IS_period_max, is3, is3src,
       .IS_steady, .IS_steady_se, .IS_random_mixing, .dynamic_angle, .layer_thickness, .layer_shear_rate,
       (if .layer_shear_rate == null then null else ((($rpm|tonumber) * 2 * 3.141592653589793 / 60 * .layer_shear_rate) | sqrt) / (2 * 3.141592653589793) end),
       ([.phase.cut[] | select(.depth_fraction > 0)] | length), .revolutions, .wall_time] | @csv' "$j"
  done | sort -t, -k1,1 -k2,2n
} > "$here/baffle_series.csv"
# Conditions from each run's resolved case: drum diameter 2 R, densities, diameters (species 1 = d).
{
  echo "label,IS,IS_se,drum_diameter_m,rpm,fill,rho1_kg_m3,rho2_kg_m3,d1_m,d2_m,theta_deg,shear_rate_1_s"
  for j in "${runs[@]}"; do
    b=$(basename "$j" .json)
    toml=$(jq -r .case_resolved_toml "$j")
    get() { printf '%s\n' "$toml" | awk -v t="[$1]" -v k="$2" '$0==t{on=1;next} /^\[/{on=0} on && $1==k {print $3; exit}'; }
    d=$(get particle d); R=$(get tumbler radius); r1=$(get material rho); r2=$(get species2 rho); dr=$(get species2 d_ratio)
    jq -r --arg l "$b" --arg d "$d" --arg R "$R" --arg r1 "$r1" --arg r2 "$r2" --arg dr "$dr" --arg rpm "${b##*_rpm}" "$jq_is3"'
      [$l, is3, .IS_steady_se, (2 * ($R|tonumber) * ($d|tonumber)), ($rpm|tonumber), .fill,
       ($r1|tonumber), ($r2|tonumber), ($d|tonumber), (($dr|tonumber) * ($d|tonumber)), .dynamic_angle, .layer_shear_rate] | @csv' "$j"
  done | sort
} > "$here/baffle_rank.csv"
column -s, -t < "$here/baffle_series.csv"
