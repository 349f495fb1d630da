#!/usr/bin/env bash
# gwflow foam: the OpenFOAM twin of a case. Default suite (no OpenFOAM needed): --write-only writes
# the case, and its numbers are the gwflow case's, recomputed here independently — the tilted
# gravity g (sin θ, 0, −cos θ), the JohnsonJackson Fr = η ρs g ds (JohnsonJacksonSchaeffer's where the case
# selects it), the cyclic p_rgh jump
# J = −(ρs α0 + ρf (1 − α0)) g sin θ L_x (L_x = 1 mm), the wall coefficients; a dry scene is refused
# with status 2; an (x, z) box's twin is meshed as the box and starts from its own αs. With `run` (ctest -L long): the rigid case runs to OpenFOAM's steady state and the
# result conserves the grains (mean αs = α0 to 1e-3) and flows downslope.
set -eu
gwflow=$1; cases=$2; mode=${3:-write}
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
near() { awk -v a="$1" -v b="$2" -v r="$3" 'BEGIN { d = a - b; if (d < 0) d = -d; s = b < 0 ? -b : b; exit !(d <= r * s) }'; }
"$gwflow" foam "$cases/rigid_bed.toml" --write-only --cells 40 --out "$tmp/r"
c=$tmp/r/case
for f in system/blockMeshDict system/controlDict system/fvSchemes system/fvSolution constant/g constant/phaseProperties \
         constant/turbulenceProperties.particles constant/thermophysicalProperties.water 0/alpha.particles 0/U.particles \
         0/Theta.particles 0/p_rgh; do test -s "$c/$f"; done
read -r gx gz < <(sed -n 's/^value (\([^ ]*\) 0 \([^)]*\));/\1 \2/p' "$c/constant/g")
near "$gx" "$(awk 'BEGIN { printf "%.15g", 9.81 * sin(22 * atan2(0, -1) / 180) }')" 1e-9
near "$gz" "$(awk 'BEGIN { printf "%.15g", -9.81 * cos(22 * atan2(0, -1) / 180) }')" 1e-9
fr=$(grep -o 'Fr [0-9.e+-]*' "$c/constant/turbulenceProperties.particles" | cut -d' ' -f2)
near "$fr" "$(awk 'BEGIN { printf "%.15g", 4e-4 * 1540 * 9.81 * 0.0037 }')" 1e-9
grep -q 'JohnsonJacksonParticleSlip; specularityCoefficient 0.9;' "$c/0/U.particles"
grep -q 'frictionalStressModel JohnsonJackson;' "$c/constant/turbulenceProperties.particles"
# closures.frictional_stress = johnson_jackson_schaeffer selects OpenFOAM's JohnsonJacksonSchaeffer, same coefficients.
"$gwflow" foam "$cases/rigid_bed.toml" --set closures.frictional_stress=johnson_jackson_schaeffer --write-only --cells 40 --out "$tmp/s" > /dev/null
grep -q 'frictionalStressModel JohnsonJacksonSchaeffer;' "$tmp/s/case/constant/turbulenceProperties.particles"
grep -q "JohnsonJacksonSchaefferCoeffs { Fr $fr;" "$tmp/s/case/constant/turbulenceProperties.particles"
grep -q 'restitutionCoefficient 0.7;' "$c/0/Theta.particles"
grep -q '(1 1 40)' "$c/system/blockMeshDict"
j=$(awk '/List<scalar> 40/ { getline; getline; print; exit }' "$c/0/p_rgh")
near "$j" "$(awk 'BEGIN { printf "%.15g", -(1540 * 0.545 + 1000 * 0.455) * 9.81 * sin(22 * atan2(0, -1) / 180) * 1e-3 }')" 1e-9
"$gwflow" foam "$cases/erodible_bed.toml" --write-only --out "$tmp/e"
grep -q 'noSlip' "$tmp/e/case/0/U.particles"
set +e; "$gwflow" foam "$cases/rigid_bed.toml" --write-only --set scene.fluid=none --out "$tmp/d" 2>/dev/null; rc=$?; set -e
test $rc -eq 2
# An (x, z) box's twin (a collapse between walls): meshed as the box, walls at its ends, the box's
# own initial αs cell by cell — the column of the case: 0.60 below 4.2 cm in the columns whose
# centres lie within 6 cm (the cut cell 0.60 × 0.2/0.5 = 0.24), its grain volume 0.60 × 0.06 ×
# 0.042 m² — and the periodic box, the free surface and --cells refused by name.
"$gwflow" foam "$cases/plane2d/collapse_dense.toml" --write-only --out "$tmp/box" > /dev/null
b=$tmp/box/case
grep -q '(30 1 16)' "$b/system/blockMeshDict" && grep -q 'left { type wall;' "$b/system/blockMeshDict" && grep -q 'right { type wall;' "$b/system/blockMeshDict"
grep -q 'left { type slip; }' "$b/0/U.particles" && grep -q 'right { type fixedFluxPressure;' "$b/0/p_rgh"
awk '/List<scalar> 480/ { getline; on = 1; next } on && /^\)/ { exit } on { k = n++; i = k % 30; j = int(k / 30);
       want = (i < 6) ? (j < 8 ? 0.6 : (j == 8 ? 0.24 : 0)) : 0; d = $1 - want; if (d < 0) d = -d; if (d > 1e-9) bad++; v += $1 * 0.01 * 0.005 }
     END { if (n != 480 || bad || (v - 0.6 * 0.06 * 0.042) ^ 2 > 1e-24) { print "alpha.particles: ", n, "cells", bad, "wrong, volume", v; exit 1 } }' "$b/0/alpha.particles"
for refusal in "domain.boundary_x:rigid_bed_box.toml" "domain.boundary_x:rigid_bed_free_surface.toml" "numerics.cells:collapse_dense.toml --cells 20"; do
  want=${refusal%%:*}; read -ra args <<<"${refusal#*:}"
  set +e; out=$("$gwflow" foam "$cases/plane2d/${args[0]}" "${args[@]:1}" --write-only --out "$tmp/refused" 2>&1); rc=$?; set -e
  [ $rc -eq 2 ] && grep -q "$want" <<<"$out" && [ ! -e "$tmp/refused/case" ] || { echo "FAIL: box twin of ${args[*]}: rc $rc, $out"; exit 1; }
done
if [ "$mode" = run ]; then
  "$gwflow" foam "$cases/rigid_bed.toml" --until 60 --out "$tmp/run"
  awk -F, 'NR > 1 { n++; a += $2; if ($3 > 0) down++ } END { m = a / n; d = m - 0.545; if (d < 0) d = -d;
           if (d > 1e-3 || down < n) { print "mean alpha", m, "downslope cells", down, "of", n; exit 1 } }' "$tmp/run/profiles.csv"
fi
echo "foam ok"
