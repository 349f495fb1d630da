#!/usr/bin/env python3
"""Calibrate the dry restitution e_d of the continuum model against a coarse-grained DEM chute,
in-process: the steady solver runs inside a Python loop (golden-section search on a χ² weighted by
the DEM's standard errors), then the best fit is drawn against the DEM profiles.
Run (after ./setup.sh):
  PYTHONPATH=build/python /usr/bin/python3 cases/python/calibrate_from_dem.py [profiles.csv]
Default data: tests/data/small_chute_cg (gwflow cg of the small 24° chute, z from the base)."""
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import gwflow  # noqa: E402

here = os.path.dirname(os.path.abspath(__file__))
data_path = sys.argv[1] if len(sys.argv) > 1 else os.path.join(here, "..", "..", "tests", "data", "small_chute_cg", "profiles.csv")
case = os.path.join(here, "..", "dem", "small_chute_continuum.toml")
dem = gwflow.load_profiles(data_path)

# The continuum scene of the DEM run: its granular column above the bed (αs ≥ 0.01).
z, alpha = dem["z"], dem["alpha_s"]
column = (z >= 0) & (alpha >= 0.01)
dz = z[1] - z[0]
depth = z[column].max() + dz / 2
alpha0 = alpha[column].sum() * dz / depth
# η and φ as the dry-series pipeline calibrated them (cases/pipeline/dry_series.sh); e_d is fitted here.
# (The closure-by-closure fits of `gwflow closures`, η = 0.030 and φ = 27.4°, jam this column.)
fixed = [f"scene.depth={depth:.5g}", f"scene.mean_solid_fraction={alpha0:.4f}", "friction.coefficient=0.0839",
         "grains.friction_angle_deg=25.07"]
fields = ("alpha_s", "u_s", "theta")
inside = column & (z >= 0.003)  # above the base's kernel reach


def chi2(e):
    r = gwflow.solve(case, overrides=fixed + [f"grains.restitution_dry={e:.6f}"])
    if not r["converged"]:
        return math.inf, None
    p = r["profiles"]
    total = 0.0
    for f in fields:
        model = np.interp(z[inside], p["z"], p[f])
        total += float((((model - dem[f][inside]) / dem[f + "_se"][inside]) ** 2).sum())
    return total, p


# Golden-section search on e_d ∈ [0.3, 0.95].
lo, hi = 0.3, 0.95
g = (math.sqrt(5) - 1) / 2
a, b = hi - g * (hi - lo), lo + g * (hi - lo)
fa, fb = chi2(a)[0], chi2(b)[0]
solves = 2
while hi - lo > 2e-3:
    if fa < fb:
        hi, b, fb = b, a, fa
        a = hi - g * (hi - lo)
        fa = chi2(a)[0]
    else:
        lo, a, fa = a, b, fb
        b = lo + g * (hi - lo)
        fb = chi2(b)[0]
    solves += 1
best = 0.5 * (lo + hi)
cost, prof = chi2(best)
points = int(inside.sum()) * len(fields)
print(f"e_d = {best:.3f} after {solves + 1} in-process solves; χ²/point = {cost / points:.1f} "
      f"(depth {depth * 1e3:.1f} mm, α0 {alpha0:.3f})")
for f in fields:
    c = gwflow.compare(prof, data_path, fields=[f])
    if c:
        print(f"  {f}: RMS {c[0]['rms']:.3g} ({100 * c[0]['relative_rms']:.0f} % of the DEM's RMS)")

fig, ax = plt.subplots(1, 3, figsize=(12, 4), sharey=True)
for k, f in enumerate(fields):
    ax[k].fill_betweenx(z * 1e3, dem[f] - dem[f + "_se"], dem[f] + dem[f + "_se"], color="0.7", alpha=0.6)
    ax[k].plot(dem[f], z * 1e3, "k-", label="DEM (coarse-grained)")
    ax[k].plot(prof[f], prof["z"] * 1e3, "r--", label=f"continuum, e_d = {best:.2f}")
    ax[k].set_xlabel(f)
    ax[k].grid(alpha=0.3)
ax[0].set_ylabel("height above the bed [mm]")
ax[0].set_ylim(0, depth * 1.15e3)
ax[1].legend(fontsize=8)
fig.tight_layout()
out = os.path.join("out", "calibrate_from_dem.png")
os.makedirs("out", exist_ok=True)
fig.savefig(out, dpi=110)
print("wrote", out)
