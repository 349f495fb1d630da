#!/usr/bin/env bash
# The whole chain on the saturated chute (cases/dem/saturated_chute.toml, 12°): DEM coupled to its
# water column → coarse-grain (z from the top of the frozen base) → calibrate φ and Eq. 19's η →
# the calibrated model → compare, with issue 6's acceptance and a plot of DEM against continuum.
# The continuum's column is the DEM's water column (its depth above the base); the grains above
# the water surface (the DEM's flow dilates past it) are outside the model's column, and the script
# says how many.
#   cases/pipeline/saturated_chute.sh [OUT]     (default out/pipeline_saturated; a DEM run in OUT is reused)
set -eu
root=$(cd "$(dirname "$0")/../.." && pwd)
g=$root/build/app/gwflow
out=${1:-out/pipeline_saturated}
py=/usr/bin/python3
s=12
mkdir -p "$out"
[ -s "$out/dem_$s/run.json" ] || "$g" dem "$root/cases/dem/saturated_chute.toml" --np 2 --out "$out/dem_$s" --no-plot
"$g" cg "$out/dem_$s" --z-origin base --out "$out/cg_$s" --no-plot > /dev/null
read -r h a0 < <($py - "$out/dem_$s/run.json" "$out/cg_$s/summary.json" "$out/cg_$s/profiles.csv" <<'PY'
import csv, json, sys
water = json.load(open(sys.argv[1]))["fluid"]["depth"]     # from the floor
h = water - json.load(open(sys.argv[2]))["z_origin_m"]     # above the base's top
r = [x for x in csv.DictReader(open(sys.argv[3])) if float(x["z"]) >= 0]
z = [float(x["z"]) for x in r]; a = [float(x["alpha_s"]) for x in r]; dz = z[1] - z[0]
below = sum(v for zz, v in zip(z, a) if zz < h) * dz; total = sum(a) * dz
print(f"{h:.5g} {below / h:.4f}")
print(f"water column h = {h * 1e3:.2f} mm above the base; {100 * (1 - below / total):.1f} % of the grains above it", file=sys.stderr)
PY
)
data="$out/cg_$s/profiles.csv@scene.depth=$h,scene.mean_solid_fraction=$a0"
# The model is compared as the coarse-graining kernel sees it (gwflow calibrate --kernel): the
# kernel of the cg runs above, from their summary (the same for every run).
kernel=$($py -c "import json, sys; m = json.load(open(sys.argv[1])); print(f\"{m['kernel']}:{m['kernel_width_m']}\")" \
  "$out/cg_$s/summary.json")
# e_d is not fitted: at this chute's Θ ~ 1e-4 m²/s² the Stokes number is ~3 and Eq. 11 clips e to 0
# over the whole column for any e_d ≤ 1, so the data cannot tell e_d (fitted, its standard error
# came out at 4.5e7).
"$g" calibrate --kernel "$kernel" "$root/cases/dem/saturated_chute_continuum.toml" "$data" \
  --fit grains.friction_angle_deg=15:40 --fit friction.coefficient=1e-5:0.1:log --out "$out/calibrated" || echo "calibration did not converge"
# What the fit matched is calibrate's fitted.csv; a cold `gwflow solve calibrated.toml` runs too, as
# a user would (calibrate warns where it lands on another steady state).
rm -rf "$out/cold_$s" "$out/solve_$s" "$out/compare_$s"  # nothing stale from an earlier run
"$g" solve "$out/calibrated/calibrated.toml" --set scene.depth=$h --set scene.mean_solid_fraction=$a0 --no-plot \
  --out "$out/cold_$s" > /dev/null || echo "no steady solution from cold"
mkdir -p "$out/solve_$s"; cp "$out/calibrated/fitted.csv" "$out/solve_$s/profiles.csv" 2>/dev/null || echo "the fit has no solution"
"$g" compare "$out/solve_$s/profiles.csv" "$out/cg_$s/profiles.csv" --fields alpha_s,u_s,theta --no-plot \
  --out "$out/compare_$s" > /dev/null || true
$py "$root/tools/pipeline_acceptance.py" "$out" $s
$py "$root/tools/plot_pipeline.py" "$out" $s && echo "wrote $out/pipeline.png"
