#!/usr/bin/env python3
"""The held-out plane-shear cell (nominal αs 0.5) against each closure set's prediction:
αs, u_s, Θ and the normal stress across the gap, the DEM's coarse-grained profiles ± 1 SE beside each set's
predicted_1.csv (cases/pipeline/plane_shear_fit.sh). usage: plot_plane_shear_fit.py OUT SET [SET ...]"""
import csv
import json
import os
import sys

from figure_style import plt, save  # tools/figure_style.py: the one look


def read(path):
    rows = list(csv.DictReader(open(path)))
    return {k: [float(r[k]) if r[k] not in ("", None) else float("nan") for r in rows] for k in rows[0]}


def main():
    out, sets = sys.argv[1], sys.argv[2:]
    dem = read(os.path.join(out, "cg_0.5", "profiles.csv"))
    gap = max(read(os.path.join(out, sets[0], "calibrated", "predicted_1.csv"))["z"]) * 1.0
    keep = [i for i, z in enumerate(dem["z"]) if -0.5e-3 <= z <= gap + 0.5e-3]
    panels = (("alpha_s", "solid fraction αs", 1.0), ("u_s", "grain velocity u_s [m/s]", 1.0),
              ("theta", "granular temperature Θ [m²/s²]", 1.0), ("p_s", "normal stress σ_zz [Pa]", 1.0))
    fig, ax = plt.subplots(1, 4, figsize=(15, 4.6), sharey=True)
    for axis, (key, label, _) in zip(ax, panels):
        # The model's p_s is its normal stress (no normal deviator in steady simple shear); the DEM's
        # is its σ_zz (its p_s is the mean of the three normal stresses, which differ near the walls).
        dem_key = "sigma_zz" if key == "p_s" else key
        z = [1e3 * dem["z"][i] for i in keep]
        v = [dem[dem_key][i] for i in keep]
        se = [dem.get(dem_key + "_se", [0.0] * len(dem["z"]))[i] for i in keep]
        axis.fill_betweenx(z, [a - b for a, b in zip(v, se)], [a + b for a, b in zip(v, se)], color="0.75", label="DEM ± 1 SE")
        axis.plot(v, z, "k", lw=1.8, label="DEM (coarse-grained)")
        for k, name in enumerate(sets):
            p = os.path.join(out, name, "calibrated", "predicted_1.csv")
            if not os.path.exists(p):
                continue
            m = read(p)
            axis.plot(m[key], [1e3 * x for x in m["z"]], color=f"C{k}", lw=1.3, label=name)
        axis.set_xlabel(label)
        axis.grid(alpha=0.3)
    ax[0].set_ylabel("height above the lower wall z [mm]")
    ax[-1].legend(fontsize=8)
    contact = json.load(open(os.path.join(out, "dem_0.5", "run.json")))["contact"]
    fig.suptitle(f"Held-out plane-shear cell (nominal αs 0.5; e = {contact['restitution']:g}, μ = {contact['friction']:g}) "
                 "against each set fitted on 0.3, 0.4 and 0.6", fontsize=10)
    save(fig, os.path.join(out, "plane_shear_fit.png"))


if __name__ == "__main__":
    main()
