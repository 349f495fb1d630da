#!/usr/bin/env bash
# The front-following start's second path, in ρs, on the stress sweep's case 964 (exact inputs;
# 155 mm of 0.50 mm grains of 1,127 kg/m³ in water on a rigid bed at 9.5°): every other start fails,
# and so does the path in μf (it stalls at 0.046 Pa s, SteadyFront.DeepColumnOfFineLightGrains…).
# From grains of 2,650 kg/m³ (numerics.front_following_grain_density; that scene is solved by the
# transient start) the path in ρs comes to 1,174 kg/m³ (m = 0.97) in its 500 legs, and Newton goes
# straight to the scene from there (220 regrids, surface u_s 81.11 m/s when the test was written; docs/stress-sweep.md).
# It must converge on its own grid and say from where; the grains' inventory is the scene's,
# ∫αs dz = α0 h (the solver's constraint, recomputed here from the profile's cells). The sweep's
# command as is: about 35 min on one core.
set -eu
gwflow=$1; cases=$2
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
cmd=$("$gwflow" sweep "$cases/sweeps/stress.toml" --only 964 --print-cases)
"$gwflow" ${cmd#gwflow } --out "$tmp/o" --no-plot
/usr/bin/python3 - "$tmp/o" <<'PY'
import csv, json, sys
out = sys.argv[1]
s = json.load(open(f"{out}/summary.json"))
assert s["converged"] and s["grid"] == "front_following" and s["regrids"] > 0, s["message"]
assert "from grains of 2650 kg/m³" in s["message"], s["message"]
rows = list(csv.DictReader(open(f"{out}/profiles.csv")))
z = [float(r["z"]) for r in rows]
a = [float(r["alpha_s"]) for r in rows]
h, n = 0.15497476562721055, len(z)
faces = [0.0]
for c in z: faces.append(2 * c - faces[-1])
assert abs(faces[-1] - h) < 1e-7 * h, faces[-1]  # centres printed to 10 digits
widths = [faces[i + 1] - faces[i] for i in range(n)]
inventory = sum(ai * wi for ai, wi in zip(a, widths)) / h
assert abs(inventory - 0.53565869537292965) < 1e-8, inventory
print(f"case 964 on its own grid: surface u_s {s['surface_solid_velocity_m_s']:.4f} m/s, {s['regrids']} regrids, "
      f"cells {1e3 * min(widths):.3g}-{1e3 * max(widths):.3g} mm, mean αs {inventory:.10f}; {s['message'][-160:]}")
PY
