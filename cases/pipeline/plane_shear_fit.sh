#!/usr/bin/env bash
# Closures fitted on the DEM plane-shear cells, and a held-out packing predicted. The DEM cell of
# cases/dem/plane_shear/cell.toml (2 mm grains, e = 0.9, μ = 0.5, gap 10 d, U = 0.5 m/s, no
# gravity) at nominal αs 0.3, 0.4, 0.5 and 0.6 → coarse-grained with z from the lower wall's
# layer (the continuum's bed) → each closure set below calibrated on 0.3, 0.4 and 0.6 as the
# continuum's plane shear between walls (cases/plane_shear.toml: e_d, φ, Eq. 19's η and the walls'
# specularity ψ fitted, plus the set's own constants; on the profiles, or on the profiles and the
# grains' stresses) → 0.5 predicted with no refit. The table
# (OUT/plane_shear_fit.md) gives RMS(αs), RMS(u_s)/RMS(u_s,DEM) and RMS(Θ)/RMS(Θ_DEM) across the
# gap, fitted and predicted, the constants, and the held-out cell's wall stresses (not fitted)
# against the DEM's; the figure (OUT/plane_shear_fit.png) the held-out cell's profiles.
#   cases/pipeline/plane_shear_fit.sh [OUT]   (default out/plane_shear_fit; DEM runs in OUT are reused)
set -eu
root=$(cd "$(dirname "$0")/../.." && pwd)
g=$root/build/app/gwflow
out=${1:-out/plane_shear_fit}
py=/usr/bin/python3
mkdir -p "$out"
e=0.9; mu=0.5
declare -A data
for a in 0.3 0.4 0.5 0.6; do
  run=$out/dem_$a
  [ -s "$run/run.json" ] || "$g" dem "$root/cases/dem/plane_shear/cell.toml" --set shear.solid_fraction=$a \
    --set contact.restitution=$e --set base.restitution=$e --set contact.friction=$mu --out "$run" --no-plot > "$out/dem_$a.log"
  [ "$out/cg_$a/profiles.csv" -nt "$run/run.json" ] || "$g" cg "$run" --z-origin base --out "$out/cg_$a" --no-plot > /dev/null
  read -r gap a0 < <($py -c "import json, sys; s = json.load(open(sys.argv[1]))['shear']; print(s['nominal_gap'], s['mean_solid_fraction_nominal'])" "$run/run.json")
  data[$a]="$out/cg_$a/profiles.csv@scene.depth=$gap,scene.mean_solid_fraction=$a0"
done
kernel=$($py -c "import json, sys; m = json.load(open(sys.argv[1])); print(f\"{m['kernel']}:{m['kernel_width_m']}\")" "$out/cg_0.3/summary.json")
base_fits="--fit grains.restitution_dry=0.3:0.99 --fit grains.friction_angle_deg=10:40 --fit friction.coefficient=1e-5:0.1:log --fit wall.specularity=0.01:1:log"
starts="--start grains.friction_angle_deg=15,25 --start friction.coefficient=1e-4,1e-2 --start wall.specularity=0.1,0.8 --start-fits 3"
# name | case keys | the set's own fits | the fields fitted (the profiles, or the stresses too: the
# grains' σ_zz and τ across the gap, which the profiles alone leave at half the DEM's)
profiles=alpha_s,u_s,theta; stresses=alpha_s,u_s,theta,sigma_zz,tau
radial="closures.radial_distribution=chialvo_sundaresan closures.random_close_packing=0.63|--fit closures.random_close_packing=0.605:0.66"
sets=(
  "paper|||$profiles"
  "radial_chialvo_sundaresan|$radial|$profiles"
  "mu_i|closures.frictional_stress=mu_i|--fit friction.mu_i_increase=0.01:1:log|$profiles"
  "paper_with_stresses|||$stresses"
  "radial_chialvo_sundaresan_with_stresses|$radial|$stresses"
)
names=()
for entry in "${sets[@]}"; do
  IFS='|' read -r name keys own fields <<<"$entry"
  names+=("$name")
  rm -rf "$out/$name"; mkdir -p "$out/$name"
  args=(); for kv in $keys; do args+=(--set "$kv"); done
  echo "== $name"
  # shellcheck disable=SC2086
  "$g" calibrate --kernel "$kernel" "$root/cases/plane_shear.toml" "${data[0.3]}" "${data[0.4]}" "${data[0.6]}" \
    --predict "${data[0.5]}" "${args[@]}" --fields "$fields" $base_fits $own $starts --out "$out/$name/calibrated" \
    > "$out/$name/calibrate.log" 2>&1 || true
  grep -E " = |steady solves|warning|error" "$out/$name/calibrate.log" || true
  for pair in fitted_1:0.3 fitted_2:0.4 fitted_3:0.6 predicted_1:0.5; do
    f=${pair%%:*}; a=${pair##*:}
    [ -s "$out/$name/calibrated/$f.csv" ] || continue
    "$g" compare "$out/$name/calibrated/$f.csv" "$out/cg_$a/profiles.csv" --fields alpha_s,u_s,theta --no-plot \
      --out "$out/$name/compare_$a" > /dev/null || true
  done
  # The held-out cell's wall stresses, which nothing was fitted to: a cold solve of it.
  held=(); IFS=',' read -ra kv <<<"${data[0.5]#*@}"; for k in "${kv[@]}"; do held+=(--set "$k"); done
  [ -s "$out/$name/calibrated/calibrated.toml" ] && "$g" solve "$out/$name/calibrated/calibrated.toml" "${held[@]}" --no-plot \
    --out "$out/$name/solve_0.5" > /dev/null 2>&1 || true
done
$py - "$out" "${names[@]}" <<'PY'
import json, os, sys
out, names = sys.argv[1], sys.argv[2:]
dem = json.load(open(os.path.join(out, "dem_0.5", "run.json")))["shear"]
lines = ["| set | fitted constants (± σ) | fitted αs 0.3 | fitted 0.4 | fitted 0.6 | **predicted 0.5** | predicted walls: σ_n / σ_n,DEM, τ / τ_DEM |",
         "|---|---|---|---|---|---|---|"]
for n in names:
    cal = os.path.join(out, n, "calibrated", "calibration.json")
    if not os.path.exists(cal):
        lines.append(f"| {n} | no fit | | | | |"); continue
    p = json.load(open(cal))["parameters"]
    consts = ", ".join(f"{k.split('.')[-1]} = {v['value']:.3g} ± {v['standard_error']:.2g}" for k, v in p.items())
    cells = []
    for a in ("0.3", "0.4", "0.6", "0.5"):
        c = os.path.join(out, n, f"compare_{a}", "compare.json")
        if not os.path.exists(c):
            cells.append("—"); continue
        f = json.load(open(c))["fields"]
        cells.append(f"{f['alpha_s']['rms']:.3f} / {f['u_s']['relative_rms']:.3f} / {f['theta']['relative_rms']:.3f}")
    cells[-1] = f"**{cells[-1]}**"
    sj = os.path.join(out, n, "solve_0.5", "summary.json")
    walls = "—"
    if os.path.exists(sj) and json.load(open(sj)).get("converged"):
        ps = json.load(open(sj))["plane_shear"]
        walls = f"{ps['normal_stress_Pa'] / dem['wall_normal_stress']:.2f}, {ps['shear_stress_Pa'] / dem['wall_shear_stress']:.2f}"
    lines.append(f"| {n} | {consts} | " + " | ".join(cells) + f" | {walls} |")
lines += ["", "Each cell: RMS(αs) / RMS(u_s)/RMS(u_s,DEM) / RMS(Θ)/RMS(Θ_DEM) across the gap (gwflow compare). The held-out "
          "cell's wall stresses (a cold `gwflow solve` of it; the _with_stresses sets fitted the other cells' σ_zz and τ) against the "
          f"DEM cell's, σ_n = {dem['wall_normal_stress']:.3g} ± {dem['wall_normal_stress_se']:.2g} Pa, "
          f"τ = {dem['wall_shear_stress']:.3g} ± {dem['wall_shear_stress_se']:.2g} Pa."]
open(os.path.join(out, "plane_shear_fit.md"), "w").write("\n".join(lines) + "\n")
print("\n".join(lines))
PY
$py "$root/tools/plot_plane_shear_fit.py" "$out" "${names[@]}" && echo "wrote $out/plane_shear_fit.png"
