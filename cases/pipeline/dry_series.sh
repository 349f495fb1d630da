#!/usr/bin/env bash
# The whole chain on the dry chute series (cases/dem/dry_series, 23°, 24°, 25°): DEM → coarse-grain
# (z from the top of the frozen base, the continuum's bed) → calibrate e_d, φ and Eq. 19's η against
# the three runs at once → solve the calibrated case at each slope → compare, with the acceptance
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
"$g" calibrate "$root/cases/dem/small_chute_continuum.toml" "${data[@]}" --fit grains.restitution_dry=0.3:0.95 \
  --fit grains.friction_angle_deg=15:40 --fit friction.coefficient=1e-5:0.1 --out "$out/calibrated" || echo "calibration did not converge"
for d in "${data[@]}"; do
  s=$(sed 's/.*slope_deg=\([0-9.]*\),.*/\1/' <<<"$d"); sets=$(sed 's/.*@//' <<<"$d" | tr ',' ' ')
  args=(); for kv in $sets; do args+=(--set "$kv"); done
  "$g" solve "$out/calibrated/calibrated.toml" "${args[@]}" --no-plot --out "$out/solve_$s" > /dev/null || echo "slope $s: no steady solution"
  "$g" compare "$out/solve_$s/profiles.csv" "$out/cg_$s/profiles.csv" --fields alpha_s,u_s,theta --no-plot --out "$out/compare_$s" > /dev/null || true
done
$py - "$out" $slopes <<'PY'
import csv, json, sys, os
out, slopes = sys.argv[1], sys.argv[2:]
rows = []
for s in slopes:
    f = f"{out}/compare_{s}/compare.csv"
    if not os.path.exists(f):
        print(f"{s}°: no comparison"); continue
    c = {r["field"]: float(r["rms"]) for r in csv.DictReader(open(f))}
    dem = [x for x in csv.DictReader(open(f"{out}/cg_{s}/profiles.csv")) if float(x["z"]) >= 0 and float(x["alpha_s"]) >= 0.01]
    u_surf = max(float(x["u_s"]) for x in dem); th = sum(float(x["theta"]) for x in dem) / len(dem)
    m = {"slope": s, "rms_alpha_s": c["alpha_s"], "rms_u_over_surface": c["u_s"] / u_surf, "rms_theta_over_mean": c["theta"] / th}
    m["accepted"] = m["rms_alpha_s"] <= 0.03 and m["rms_u_over_surface"] <= 0.05 and m["rms_theta_over_mean"] <= 0.4
    rows.append(m)
    print(f"{s}°: RMS(αs) = {m['rms_alpha_s']:.3f} (≤ 0.03), RMS(u_s)/u_surf = {m['rms_u_over_surface']:.3f} (≤ 0.05), "
          f"RMS(Θ)/mean(Θ) = {m['rms_theta_over_mean']:.2f} (≤ 0.4): {'accepted' if m['accepted'] else 'NOT accepted'}")
json.dump(rows, open(f"{out}/acceptance.json", "w"), indent=2)
PY
$py "$root/tools/plot_pipeline.py" "$out" $slopes && echo "wrote $out/pipeline.png"
