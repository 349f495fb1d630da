#!/usr/bin/env bash
# Which closure set predicts particle data it was not fitted to? Every set below is calibrated on
# the dry DEM chutes at 23° and 25° (its constants by gwflow calibrate, σ and correlations in its
# calibration.json) and predicts 24° and the saturated chute at 12° with no refit (gwflow calibrate
# --predict). Each set's fitted
# and predicted profiles are scored against the coarse-grained DEM with SedFoam's measures
# (RMS(αs), RMS(u_s)/u_surface, RMS(Θ)/mean(Θ)); tools/rank_closures.py writes the table
# (OUT/ranking.{md,csv,json}) and the predicted-slope figure (OUT/ranking.png). Each set then
# predicts the DEM plane-shear cells of the same grains with no refit, in the homogeneous limit at
# the cells' own αs and γ̇ and between walls (OUT/ranking_plane_shear.png).
#   cases/pipeline/rank_closures.sh [OUT]   (default out/ranking; DEM runs already in OUT are reused)
set -eu
root=$(cd "$(dirname "$0")/../.." && pwd)
g=$root/build/app/gwflow
out=${1:-out/ranking}
py=/usr/bin/python3
mkdir -p "$out"
source "$root/cases/pipeline/dry_series_data.sh"
# The saturated chute of the same grains (saturated_chute_data.sh), predicted by each dry-fitted set
# in its water with no refit: the wet closures (Eq. 11's e(St), the drag, Γ) with nothing fitted to them.
source "$root/cases/pipeline/saturated_chute_data.sh"
[ "$saturated_kernel" = "$kernel" ] || echo "warning: the saturated run's cg kernel $saturated_kernel is not the dry runs' $kernel"
read -r sat_slope rho_f mu_f < <($py -c "import tomllib, sys; c = tomllib.load(open(sys.argv[1], 'rb')); print(c['scene']['slope_deg'], c['fluid']['density'], c['fluid']['viscosity'])" \
  "$root/cases/dem/saturated_chute.toml")
saturated_run="$saturated_data,scene.fluid=water,fluid.density=$rho_f,fluid.viscosity=$mu_f,scene.slope_deg=$sat_slope"
case_file=$root/cases/dem/small_chute_continuum.toml
# Each set fits Eq. 19's η and φ, and e_d where it is not the grains' own (frictional_restitution
# and dense take the DEM grains' e = 0.8 and μ = 0.5 of cases/dem/dry_series: with e_eff a fitted
# e_d would only shift by a constant), plus the constants of its own closures. Every fit starts
# from the same grid of starts (every combination of the values below), from the three of lowest
# cost, and keeps the lowest final cost: the scene has a jammed branch, and a fit started on it
# stays there; extended kinetic theory's c has no gradient where L = ds everywhere.
# name | case keys (key=value …) | fits (key=lower:upper[:log] …) | starts (key=v1,v2 …)
e_d=grains.restitution_dry=0.3:0.95; phi=grains.friction_angle_deg=15:40; eta=friction.coefficient=1e-5:0.1:log
ac=closures.random_close_packing=0.55:0.66; c=closures.correlation_constant=0.05:20:log
base_starts="grains.friction_angle_deg=15,20,25,30 friction.coefficient=1e-4,1e-2"
e_starts="grains.restitution_dry=0.5,0.7,0.9"
own_grains="closures.frictional_restitution=chialvo_sundaresan grains.contact_friction=0.5 grains.restitution_dry=0.8"
# Pailha & Pouliquen's dilatancy on μ(I): K and α_c fitted, from K = 1 and α_c = 0.6.
dilatancy="closures.dilatancy=pailha_pouliquen friction.dilatancy_coefficient=1 friction.dilatancy_packing=0.6"
dil_k=friction.dilatancy_coefficient=0.05:50:log; dil_ac=friction.dilatancy_packing=0.5:0.65
dense_keys="closures.radial_distribution=chialvo_sundaresan closures.dissipation=jenkins_extended closures.frictional_stress=mu_i"
sets=(
  "paper||$e_d $phi $eta|$e_starts"
  "radial_chialvo_sundaresan|closures.radial_distribution=chialvo_sundaresan|$e_d $phi $eta $ac|$e_starts"
  "radial_torquato|closures.radial_distribution=torquato|$e_d $phi $eta $ac|$e_starts"
  "extended_kinetic_theory|closures.dissipation=jenkins_extended|$e_d $phi $eta $c|$e_starts closures.correlation_constant=0.5,2,8"
  "frictional_restitution|$own_grains|$phi $eta|"
  "mu_i|closures.frictional_stress=mu_i|$e_d $phi $eta friction.mu_i_increase=0.01:1:log|$e_starts"
  "mu_i_dilatancy|closures.frictional_stress=mu_i $dilatancy|$e_d $phi $eta friction.mu_i_increase=0.01:1:log $dil_k $dil_ac|$e_starts friction.dilatancy_coefficient=0.5,4"
  "dense|$dense_keys $own_grains|$phi $eta $ac $c|closures.correlation_constant=0.5,2,8"
  "dense_fitted_restitution|$dense_keys|$e_d $phi $eta $ac $c|$e_starts closures.correlation_constant=0.5,2,8"
)
names=()
for entry in "${sets[@]}"; do
  IFS='|' read -r name keys fits more_starts <<<"$entry"
  names+=("$name")
  dir=$out/$name
  rm -rf "$dir"; mkdir -p "$dir"  # nothing stale from an earlier run
  args=(); for kv in $keys; do args+=(--set "$kv"); done
  for f in $fits; do args+=(--fit "$f"); done
  for s in $base_starts $more_starts; do args+=(--start "$s"); done
  args+=(--start-fits 3)
  echo "== $name"
  start=$(date +%s.%N)
  "$g" calibrate --kernel "$kernel" "$case_file" "${series_data[23]}" "${series_data[25]}" --predict "${series_data[24]}" \
    --predict "$saturated_run" \
    "${args[@]}" --out "$dir/calibrated" > "$dir/calibrate.log" 2>&1 || true
  $py -c "import sys; print(float(sys.argv[2]) - float(sys.argv[1]))" "$start" "$(date +%s.%N)" > "$dir/seconds"
  grep -E " = |steady solves|warning|error" "$dir/calibrate.log" || true
  for pair in "fitted_1:23" "fitted_2:25" "predicted_1:24" "predicted_2:12"; do
    f=${pair%%:*}; s=${pair##*:}
    [ -s "$dir/calibrated/$f.csv" ] || continue
    "$g" compare "$dir/calibrated/$f.csv" "$out/cg_$s/profiles.csv" --fields alpha_s,u_s,theta --no-plot \
      --out "$dir/compare_$s" > /dev/null || true
  done
done
# The plane-shear cells of the same grains (the DEM series, cases/dem/plane_shear/series.sh; the
# stored one unless PLANE_SHEAR_SERIES names a fresh series.csv), predicted by each chute-fitted set
# in the homogeneous-shear limit (gwflow shear), with no refit.
series=${PLANE_SHEAR_SERIES:-$root/docs/data/dem_plane_shear_series.csv}
read -r e_grains mu_grains < <($py -c "import tomllib, sys; c = tomllib.load(open(sys.argv[1], 'rb'))['contact']; print(c['restitution'], c['friction'])" \
  "$root/cases/dem/dry_series/slope_24.toml")
read -r cell_gap cell_speed < <($py -c "import tomllib, sys; c = tomllib.load(open(sys.argv[1], 'rb')); print(c['shear']['gap_d'] * c['grains']['diameter'], c['shear']['wall_speed'])" \
  "$root/cases/dem/plane_shear/cell.toml")
for name in "${names[@]}"; do
  cal=$out/$name/calibrated
  [ -s "$cal/calibration.json" ] || continue
  $py "$root/tools/shear_points.py" "$series" "$cal/calibration.json" "$out/$name/shear_points.csv" "$e_grains" "$mu_grains"
  "$g" shear "$cal/calibrated.toml" --points "$out/$name/shear_points.csv" --out "$out/$name/shear" --no-plot > /dev/null || true
  # … and between walls (scene.kind = plane_shear): the cell's gap, wall speed and nominal αs, walls
  # of specularity PLANE_SHEAR_SPECULARITY (0.5 unless set) and the run's restitution; the bulk's αs
  # and shear rate are then the model's, not the DEM's.
  $py "$root/tools/plane_shear_twins.py" "$g" "$cal/calibrated.toml" "$out/$name/shear_points.csv" "$cell_gap" "$cell_speed" \
    "${PLANE_SHEAR_SPECULARITY:-0.5}" "$out/$name/walled" || true
done
$py "$root/tools/rank_closures.py" "$out" "${names[@]}"
