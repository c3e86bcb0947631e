#!/usr/bin/env bash
# The phase-averaged solid fraction and velocity of one `segflow dem` tumbler output, as a long
# CSV (phase, xi, eta, phi, u, w; cells holding solid only). Usage: fields_csv.sh RUN.h5 OUT.csv
# xi: along the chord (downstream), eta: up from it, in the surface frame (m); u, w: the solid
# velocity along xi and eta (m/s). Phase p: baffle angle in [p, p+1) 360/P deg from the bottom.
set -euo pipefail
h5=$1
out=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
for d in xi eta phi u w; do
  h5dump -y -w 0 -m "%.7g" -d "/tumbler/phase/$d" -o "$tmp/$d.raw" "$h5" > /dev/null
  tr -s ', \n' '\n' < "$tmp/$d.raw" | sed '/^$/d' > "$tmp/$d"
done
C=$(wc -l < "$tmp/xi")
R=$(wc -l < "$tmp/eta")
{
  echo "phase,xi_m,eta_m,phi,u_m_s,w_m_s"
  paste -d, "$tmp/phi" "$tmp/u" "$tmp/w" | awk -F, -v C="$C" -v R="$R" -v xf="$tmp/xi" -v ef="$tmp/eta" '
    BEGIN { while ((getline v < xf) > 0) xi[n++] = v; while ((getline v < ef) > 0) eta[m++] = v }
    { k = NR - 1; p = int(k / (C * R)); c = int((k % (C * R)) / R); r = k % R
      if ($1 != "nan" && $1 + 0 > 0) printf "%d,%s,%s,%s,%s,%s\n", p, xi[c], eta[r], $1, $2, $3 }'
} > "$out"
