#!/usr/bin/env bash
# The whole chain on the dry chute series (cases/dem/dry_series, 23°, 24°, 25°): DEM → coarse-grain
# (z from the top of the frozen base, the continuum's bed) → calibrate e_d, φ and Eq. 19's η against
# the three runs at once → the calibrated model at each slope → compare, with the acceptance
# measures (RMS(αs), RMS(u_s)/u_surface, RMS(Θ)/mean(Θ)) and a plot of DEM against continuum.
#   cases/pipeline/dry_series.sh [OUT]     (default out/pipeline; DEM runs already in OUT are reused)
set -eu
root=$(cd "$(dirname "$0")/../.." && pwd)
g=$root/build/app/gwflow
out=${1:-out/pipeline}
py=/usr/bin/python3
mkdir -p "$out"
slopes="23 24 25"
data=()
for s in $slopes; do
  [ -s "$out/dem_$s/run.json" ] || "$g" dem "$root/cases/dem/dry_series/slope_$s.toml" --np 2 --out "$out/dem_$s" --no-plot
  "$g" cg "$out/dem_$s" --z-origin base --out "$out/cg_$s" --no-plot > /dev/null
  # The continuum scene of this run: its slope, and the height and mean solid fraction of its
  # granular column above the bed (where αs falls below 0.01, the solver's granular surface).
  read -r h a0 < <($py - "$out/cg_$s/profiles.csv" <<'PY'
import csv, sys
r = [x for x in csv.DictReader(open(sys.argv[1])) if float(x["z"]) >= 0]
z = [float(x["z"]) for x in r]; a = [float(x["alpha_s"]) for x in r]
top = max(i for i, v in enumerate(a) if v >= 0.01)
dz = z[1] - z[0]; h = z[top] + dz / 2
print(f"{h:.5g} {sum(a[:top + 1]) * dz / h:.4f}")
PY
)
  echo "slope $s°: granular column h = $h m, α0 = $a0"
  data+=("$out/cg_$s/profiles.csv@scene.slope_deg=$s,scene.depth=$h,scene.mean_solid_fraction=$a0")
done
# The model is compared as the coarse-graining kernel sees it (gwflow calibrate --kernel): the
# kernel of the cg runs above, from their summary (the same for every run).
kernel=$($py -c "import json, sys; m = json.load(open(sys.argv[1])); print(f\"{m['kernel']}:{m['kernel_width_m']}\")" \
  "$out/cg_$s/summary.json")
"$g" calibrate --kernel "$kernel" "$root/cases/dem/small_chute_continuum.toml" "${data[@]}" --fit grains.restitution_dry=0.3:0.95 \
  --fit grains.friction_angle_deg=15:40 --fit friction.coefficient=1e-5:0.1:log --out "$out/calibrated" || echo "calibration did not converge"
# What the fit matched is calibrate's fitted_<k>.csv; `gwflow solve calibrated.toml` from cold is
# run too, as a user would, and where it lands on another steady state calibrate has warned.
k=0
for d in "${data[@]}"; do
  k=$((k + 1))
  s=$(sed 's/.*slope_deg=\([0-9.]*\),.*/\1/' <<<"$d"); sets=$(sed 's/.*@//' <<<"$d" | tr ',' ' ')
  args=(); for kv in $sets; do args+=(--set "$kv"); done
  rm -rf "$out/cold_$s" "$out/solve_$s" "$out/compare_$s"  # nothing stale from an earlier run
  "$g" solve "$out/calibrated/calibrated.toml" "${args[@]}" --no-plot --out "$out/cold_$s" > /dev/null || echo "slope $s: no steady solution from cold"
  mkdir -p "$out/solve_$s"; cp "$out/calibrated/fitted_$k.csv" "$out/solve_$s/profiles.csv" 2>/dev/null || echo "slope $s: the fit has no solution"
  "$g" compare "$out/solve_$s/profiles.csv" "$out/cg_$s/profiles.csv" --fields alpha_s,u_s,theta --no-plot --out "$out/compare_$s" > /dev/null || true
done
$py "$root/tools/pipeline_acceptance.py" "$out" $slopes
$py "$root/tools/plot_pipeline.py" "$out" $slopes && echo "wrote $out/pipeline.png"
