#!/usr/bin/env bash
# The front-following start on the stress sweep's case 106 (exact inputs; 54.5 mm of 0.53 mm grains
# of 3,000 kg/m³ in water on an erodible bed at 24.2°), with the other last starts off so that it
# runs at once (the full cold path reaches it after about 3 min): no other start finds this flow
# on the scene's uniform 100 cells. It must converge on its own
# grid, and say so (summary.json: grid, regrids); profiles.csv's z are that grid's centres, which
# crowd at αs's jumps (the narrowest cell under a fifth of h/N); the grains' inventory is the
# scene's, ∫αs dz = α0 h (the solver's constraint, recomputed here from the profile's cells).
# About 12 min on one core.
set -eu
gwflow=$1; cases=$2
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
cmd=$("$gwflow" sweep "$cases/sweeps/stress.toml" --only 106 --print-cases)
"$gwflow" ${cmd#gwflow } --set numerics.transient_start=false --set numerics.depth_start=false \
  --set numerics.coarse_start=false --out "$tmp/o" --no-plot
/usr/bin/python3 - "$tmp/o" <<'PY'
import csv, json, sys
out = sys.argv[1]
s = json.load(open(f"{out}/summary.json"))
assert s["converged"] and s["grid"] == "front_following" and s["regrids"] > 0, s["message"]
z = [float(r["z"]) for r in csv.DictReader(open(f"{out}/profiles.csv"))]
a = [float(r["alpha_s"]) for r in csv.DictReader(open(f"{out}/profiles.csv"))]
h, n = 0.054533066189166375, len(z)
# faces from the centres: the bed at 0, each face the previous one plus twice the gap to the centre
faces = [0.0]
for c in z: faces.append(2 * c - faces[-1])
assert abs(faces[-1] - h) < 1e-7 * h, faces[-1]  # centres printed to 10 digits
widths = [faces[i + 1] - faces[i] for i in range(n)]
assert min(widths) < 0.2 * h / n, min(widths)
inventory = sum(ai * wi for ai, wi in zip(a, widths)) / h
assert abs(inventory - 0.31488061598135397) < 1e-8, inventory
print(f"case 106 on its own grid: surface u_s {s['surface_solid_velocity_m_s']:.4f} m/s, {s['regrids']} regrids, "
      f"cells {1e3 * min(widths):.3g}-{1e3 * max(widths):.3g} mm, mean αs {inventory:.10f}")
PY
