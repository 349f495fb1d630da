#!/usr/bin/env bash
# The plane-shear series: cases/dem/plane_shear/cell.toml (dry, volume-controlled) over the mean
# solid fraction 0.3–0.6, for restitution 0.7 and 0.9 and friction 0 and 0.5, each run
# coarse-grained; series.csv gathers, per run, what homogeneous-shear rheology is checked on
# (Chialvo & Sundaresan 2013; Vescovi et al. 2014): αs, Θ, the shear rate, the stresses and their
# Bagnold scalings p/(ρs d² γ̇²), τ/(ρs d² γ̇²), μ = τ/p, from the middle of the gap (more than 2 d
# from either wall). About 5 minutes on 2 cores.
#   cases/dem/plane_shear/series.sh [OUT]     (default out/dem/plane_shear_series; OUT/series.csv, OUT/series.png)
set -eu
here=$(cd "$(dirname "$0")" && pwd)
g=$here/../../../build/app/gwflow
out=${1:-out/dem/plane_shear_series}
mkdir -p "$out"
for mu in 0 0.5; do
  for e in 0.7 0.9; do
    for a in 0.3 0.4 0.5 0.6; do
      run="$out/a${a}_e${e}_mu${mu}"
      [ -s "$run/run.json" ] || "$g" dem "$here/cell.toml" --set shear.solid_fraction=$a --set contact.restitution=$e \
        --set base.restitution=$e --set contact.friction=$mu --out "$run" --no-plot > "$run.log" 2>&1 || { cat "$run.log"; exit 1; }
      "$g" cg "$run" --out "$run/cg" --no-plot > /dev/null
    done
  done
done
/usr/bin/python3 - "$out" <<'PY'
import csv, glob, json, os, sys
out = sys.argv[1]
rows = []
for run in sorted(glob.glob(os.path.join(out, "a*_e*_mu*/run.json"))):
    folder = os.path.dirname(run)
    m = json.load(open(run)); s = m["shear"]; d = m["grains"]["diameters"][0]; rho = m["grains"]["density"]
    prof = list(csv.DictReader(open(os.path.join(folder, "cg", "profiles.csv"))))
    lo, hi = s["bottom_wall_top"] + 2 * d, s["bottom_wall_top"] + s["gap"] - 2 * d
    mid = [r for r in prof if lo <= float(r["z"]) <= hi]
    mean = lambda k: sum(float(r[k]) for r in mid) / len(mid)
    z = [float(r["z"]) for r in mid]; u = [float(r["u_s"]) for r in mid]
    zm, um = sum(z) / len(z), sum(u) / len(u)
    rate = sum((a - zm) * (b - um) for a, b in zip(z, u)) / sum((a - zm) ** 2 for a in z)  # least-squares du/dz
    p, tau = s["wall_normal_stress"], s["wall_shear_stress"]
    rows.append({"solid_fraction_nominal": s["mean_solid_fraction_nominal"], "restitution": m["contact"]["restitution"],
                 "friction": m["contact"]["friction"], "solid_fraction": mean("alpha_s"), "granular_temperature": mean("theta"),
                 "shear_rate": rate, "normal_stress": p, "normal_stress_se": s["wall_normal_stress_se"], "shear_stress": tau,
                 "shear_stress_se": s["wall_shear_stress_se"], "scaled_pressure": p / (rho * d * d * rate * rate),
                 "scaled_shear_stress": tau / (rho * d * d * rate * rate), "stress_ratio": tau / p,
                 "scaled_temperature": mean("theta") / (d * d * rate * rate), "steady": m["steady"]["reached"]})
with open(os.path.join(out, "series.csv"), "w", newline="") as f:
    w = csv.DictWriter(f, fieldnames=list(rows[0])); w.writeheader(); w.writerows(rows)
print(f"wrote {os.path.join(out, 'series.csv')} ({len(rows)} runs)")
for r in rows:
    print("αs {solid_fraction:.3f} e {restitution} μ {friction}: γ̇ {shear_rate:.1f} 1/s, p/(ρ d² γ̇²) {scaled_pressure:.3g}, "
          "τ/p {stress_ratio:.3f}, Θ/(d γ̇)² {scaled_temperature:.3g}{0}".format("" if r["steady"] else "  (not steady)", **r))
PY
/usr/bin/python3 "$here/../../../tools/plot_plane_shear.py" "$out/series.csv" "$out/series.png" && echo "wrote $out/series.png"
