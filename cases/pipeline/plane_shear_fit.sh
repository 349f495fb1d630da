#!/usr/bin/env bash
# Closures fitted on the DEM plane-shear cells, and a held-out packing predicted, for each of the
# series' grains (contact restitution e 0.9 and 0.7, friction μ 0.5 and 0). The DEM cell of
# cases/dem/plane_shear/cell.toml (2 mm grains, gap 10 d, U = 0.5 m/s, no gravity) at nominal αs
# 0.3, 0.4, 0.5 and 0.6 → coarse-grained with z from the lower wall's layer (the continuum's bed)
# → each closure set below calibrated on 0.3, 0.4 and 0.6 as the continuum's plane shear between
# walls (cases/plane_shear.toml: e_d, φ, Eq. 19's η and the walls' specularity ψ fitted, plus the
# set's own constants; on the profiles, or on the profiles and the grains' stresses) → 0.5
# predicted with no refit. Per grain, OUT/e<e>_mu<μ>/plane_shear_fit.md gives RMS(αs),
# RMS(u_s)/RMS(u_s,DEM) and RMS(Θ)/RMS(Θ_DEM) across the gap, fitted and predicted, the constants,
# and the held-out cell's wall stresses (not fitted) against the DEM's, and plane_shear_fit.png the
# held-out cell's profiles; OUT/plane_shear_fit.md gathers the predictions of every grain and the
# fitted e_d beside Chialvo & Sundaresan's e_eff(e, μ) (docs/model.md), which nothing was fitted to.
#   cases/pipeline/plane_shear_fit.sh [OUT]   (default out/plane_shear_fit; DEM runs in OUT are reused)
#   about 5 minutes for the 16 DEM cells, 2 more for the fits (2 cores)
set -eu
root=$(cd "$(dirname "$0")/../.." && pwd)
g=$root/build/app/gwflow
out=${1:-out/plane_shear_fit}
py=/usr/bin/python3
mkdir -p "$out"
grains=("0.9 0.5" "0.7 0.5" "0.9 0" "0.7 0")  # contact restitution e, friction μ
for grain in "${grains[@]}"; do
  read -r e mu <<<"$grain"
  cdir=$out/e${e}_mu${mu}
  mkdir -p "$cdir"
  echo "=== e = $e, μ = $mu"
  declare -A data
  for a in 0.3 0.4 0.5 0.6; do
    run=$cdir/dem_$a
    [ -s "$run/run.json" ] || "$g" dem "$root/cases/dem/plane_shear/cell.toml" --set shear.solid_fraction=$a \
      --set contact.restitution=$e --set base.restitution=$e --set contact.friction=$mu --out "$run" --no-plot > "$cdir/dem_$a.log"
    [ "$cdir/cg_$a/profiles.csv" -nt "$run/run.json" ] || "$g" cg "$run" --z-origin base --out "$cdir/cg_$a" --no-plot > /dev/null
    read -r gap a0 < <($py -c "import json, sys; s = json.load(open(sys.argv[1]))['shear']; print(s['nominal_gap'], s['mean_solid_fraction_nominal'])" "$run/run.json")
    data[$a]="$cdir/cg_$a/profiles.csv@scene.depth=$gap,scene.mean_solid_fraction=$a0"
  done
  kernel=$($py -c "import json, sys; m = json.load(open(sys.argv[1])); print(f\"{m['kernel']}:{m['kernel_width_m']}\")" "$cdir/cg_0.3/summary.json")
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
    rm -rf "$cdir/$name"; mkdir -p "$cdir/$name"
    args=(); for kv in $keys; do args+=(--set "$kv"); done
    echo "== $name"
    # shellcheck disable=SC2086
    "$g" calibrate --kernel "$kernel" "$root/cases/plane_shear.toml" "${data[0.3]}" "${data[0.4]}" "${data[0.6]}" \
      --predict "${data[0.5]}" "${args[@]}" --fields "$fields" $base_fits $own $starts --out "$cdir/$name/calibrated" \
      > "$cdir/$name/calibrate.log" 2>&1 || true
    grep -E " = |steady solves|warning|error" "$cdir/$name/calibrate.log" || true
    for pair in fitted_1:0.3 fitted_2:0.4 fitted_3:0.6 predicted_1:0.5; do
      f=${pair%%:*}; a=${pair##*:}
      [ -s "$cdir/$name/calibrated/$f.csv" ] || continue
      "$g" compare "$cdir/$name/calibrated/$f.csv" "$cdir/cg_$a/profiles.csv" --fields alpha_s,u_s,theta --no-plot \
        --out "$cdir/$name/compare_$a" > /dev/null 2>> "$cdir/$name/compare.log" || true
    done
    # The held-out cell's wall stresses, which nothing was fitted to: a cold solve of it.
    held=(); IFS=',' read -ra kv <<<"${data[0.5]#*@}"; for k in "${kv[@]}"; do held+=(--set "$k"); done
    [ -s "$cdir/$name/calibrated/calibrated.toml" ] && "$g" solve "$cdir/$name/calibrated/calibrated.toml" "${held[@]}" --no-plot \
      --out "$cdir/$name/solve_0.5" > /dev/null 2>&1 || true
  done
  $py - "$cdir" "${names[@]}" <<'PY'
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
  $py "$root/tools/plot_plane_shear_fit.py" "$cdir" "${names[@]}" && echo "wrote $cdir/plane_shear_fit.png"
done
# Every grain's prediction side by side, and the fitted e_d against the frictional grains'
# effective restitution e − (3/2) μ exp(−3μ) (Chialvo & Sundaresan 2013; docs/model.md).
$py - "$out" "${grains[@]}" <<'PY'
import json, math, os, sys
out, grains = sys.argv[1], [g.split() for g in sys.argv[2:]]
sets = None
rows = ["| grains (contact e, μ) | e_eff(e, μ) | set | fitted e_d (± σ) | **predicted 0.5**: RMS(αs) / u_s / Θ | walls σ_n, τ / DEM's |",
        "|---|---|---|---|---|---|"]
for e, mu in grains:
    folder = os.path.join(out, f"e{e}_mu{mu}")
    eeff = float(e) - 1.5 * float(mu) * math.exp(-3 * float(mu))
    dem = json.load(open(os.path.join(folder, "dem_0.5", "run.json")))["shear"]
    names = sorted(d for d in os.listdir(folder) if os.path.isdir(os.path.join(folder, d, "calibrated")))
    for n in names:
        cal = os.path.join(folder, n, "calibrated", "calibration.json")
        ed = "no fit"
        if os.path.exists(cal):
            p = json.load(open(cal))["parameters"]["grains.restitution_dry"]
            ed = f"{p['value']:.3f} ± {p['standard_error']:.2g}"
        c = os.path.join(folder, n, "compare_0.5", "compare.json")
        pred = "—"
        if os.path.exists(c):
            f = json.load(open(c))["fields"]
            pred = f"{f['alpha_s']['rms']:.3f} / {f['u_s']['relative_rms']:.3f} / {f['theta']['relative_rms']:.3f}"
        sj = os.path.join(folder, n, "solve_0.5", "summary.json")
        walls = "—"
        if os.path.exists(sj) and json.load(open(sj)).get("converged"):
            ps = json.load(open(sj))["plane_shear"]
            walls = f"{ps['normal_stress_Pa'] / dem['wall_normal_stress']:.2f}, {ps['shear_stress_Pa'] / dem['wall_shear_stress']:.2f}"
        rows.append(f"| {e}, {mu} | {eeff:.3f} | {n} | {ed} | {pred} | {walls} |")
rows += ["", "Predicted: the held-out cell (nominal αs 0.5) from each set fitted on 0.3, 0.4 and 0.6 of the same grains; "
         "RMS(αs) / RMS(u_s)/RMS(u_s,DEM) / RMS(Θ)/RMS(Θ_DEM) across the gap, and its walls' stresses over the DEM cell's."]
open(os.path.join(out, "plane_shear_fit.md"), "w").write("\n".join(rows) + "\n")
print("\n".join(rows))
PY
echo "wrote $out/plane_shear_fit.md and $out/e*_mu*/{plane_shear_fit.md,plane_shear_fit.png}"
