#!/usr/bin/env python3
"""Solve the erodible-bed case of Table 1 over a series of slopes in-process and plot the solid
discharge and the flowing-layer thickness against the slope.
Run (after ./setup.sh):  PYTHONPATH=build/python /usr/bin/python3 cases/python/slope_series.py"""
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import gwflow  # noqa: E402

case = os.path.join(os.path.dirname(__file__), "..", "erodible_bed.toml")
slopes, discharge, layer = [], [], []
for slope in (7.5, 8.0, 8.5, 9.0, 9.5, 10.0):
    r = gwflow.solve(case, overrides=[f"scene.slope_deg={slope}"], cells=200)
    if not r["converged"]:
        print(f"{slope}°: {r['message']}")
        continue
    s = r["summary"]
    slopes.append(slope)
    discharge.append(s["solid_discharge_m2_s"] * 1e3)
    layer.append(s["flowing_layer_thickness_m"] * 1e3)
    print(f"{slope:4.1f}°: solid discharge {discharge[-1]:.3f} l/(s m), flowing layer {layer[-1]:.1f} mm")
fig, ax = plt.subplots(1, 2, figsize=(9, 3.5))
ax[0].plot(slopes, discharge, "o-")
ax[0].set_xlabel("slope [°]")
ax[0].set_ylabel("solid discharge [l/(s m)]")
ax[1].plot(slopes, layer, "o-")
ax[1].set_xlabel("slope [°]")
ax[1].set_ylabel("flowing layer [mm]")
fig.tight_layout()
os.makedirs("out", exist_ok=True)
fig.savefig("out/slope_series.png", dpi=110)
print("wrote out/slope_series.png")
