#!/usr/bin/env bash
# gwflow solve writes the four outputs; profiles.csv has exactly the documented header.
set -eu
gwflow=$1; cases=$2
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
"$gwflow" solve "$cases/erodible_bed.toml" --cells 100 --out "$tmp/e"
for f in profiles.csv summary.json fields.h5; do test -s "$tmp/e/$f" || { echo "missing $f"; exit 1; }; done
if /usr/bin/python3 -c 'import matplotlib' 2>/dev/null; then test -s "$tmp/e/profiles.png" || { echo "missing png"; exit 1; }; fi
test "$(head -1 "$tmp/e/profiles.csv")" = "z,alpha_s,u_s,u_f,theta,p_s"
test "$(($(wc -l < "$tmp/e/profiles.csv") - 1))" -eq 100
grep -q '"converged": true' "$tmp/e/summary.json"
# A dry scene leaves u_f empty.
"$gwflow" solve "$cases/erodible_bed.toml" --cells 60 --set scene.fluid=none --set scene.slope_deg=20 --no-plot --out "$tmp/d"
sed -n 2p "$tmp/d/profiles.csv" | grep -q '^[^,]*,[^,]*,[^,]*,,'
echo "outputs ok"
