#!/usr/bin/env bash
# The squeeze film against experiment: the wall and sphere collision sweeps with the chutes' soft
# grains (E = 5 MPa) and with hard ones (E = 5 GPa), drawn against the experiments' fit and the
# paper's Eq. 11 (docs/dem.md, "Lubrication"). About 5 s.
#   cases/dem/collision/run.sh [OUT]      (default out/dem/collisions; writes OUT/collisions.png)
set -eu
here=$(cd "$(dirname "$0")" && pwd)
g=$here/../../../build/app/gwflow
out=${1:-out/dem/collisions}
mkdir -p "$out"
for target in wall sphere; do
  "$g" dem "$here/sphere_$target.toml" --out "$out/${target}_soft" --no-plot > "$out/${target}_soft.log"
  "$g" dem "$here/sphere_$target.toml" --set contact.youngs_modulus=5e9 --out "$out/${target}_hard" --no-plot > "$out/${target}_hard.log"
done
/usr/bin/python3 "$here/../../../tools/plot_collisions.py" "$out/wall_soft/collisions.csv" "$out/collisions.png" "grain onto wall, E = 5 MPa" \
  "$out/wall_hard/collisions.csv" "grain onto wall, E = 5 GPa" "$out/sphere_soft/collisions.csv" "grain onto grain, E = 5 MPa" \
  "$out/sphere_hard/collisions.csv" "grain onto grain, E = 5 GPa"
echo "wrote $out/collisions.png"
