#!/usr/bin/env python3
"""Long-wave (roll-wave) verdicts of a stress sweep's steady flows (gwflow sweep's sweep.csv):
one panel per bed and fluid, each steady case at its slope against its Froude number, marked by the
depth-averaged reduction's verdict (continuum/include/gwflow/continuum/long_wave.hpp).
usage: plot_long_wave_map.py sweep.csv out.png"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

STYLE = {"stable": ("tab:green", "o"), "unstable": ("tab:red", "^"),
         "ill-posed": ("tab:purple", "x"), "error": ("black", "s")}


def main():
    rows = [r for r in csv.DictReader(open(sys.argv[1])) if r["outcome"] == "steady"]
    fig, axes = plt.subplots(2, 2, figsize=(10, 8), sharex=True, sharey=True)
    for ax, (bed, fluid) in zip(axes.flat, [("erodible", "none"), ("erodible", "water"),
                                            ("rigid", "none"), ("rigid", "water")]):
        rs = [r for r in rows if r["bed"] == bed and r["fluid"] == fluid]
        for verdict, (colour, marker) in STYLE.items():
            sel = [r for r in rs if r["long_wave_verdict"] == verdict]
            if not sel:
                continue
            # An "error" row has no Froude number: it is drawn on the lower edge.
            fr = [float(r["froude"]) if r["froude"] not in ("", "nan") else 1e-4 for r in sel]
            ax.scatter([float(r["slope_deg"]) for r in sel], fr, s=14, c=colour, marker=marker,
                       label=f"{verdict} ({len(sel)})")
        ax.axhline(2.0, color="grey", lw=0.8, ls="--")  # Jeffreys' threshold for Chezy water
        ax.set_yscale("log")
        ax.set_title(f"{bed} bed, {'dry' if fluid == 'none' else 'wet'}: {len(rs)} steady flows", fontsize=10)
        ax.legend(fontsize=7, loc="lower right")
        ax.grid(alpha=0.3)
    for ax in axes[1]:
        ax.set_xlabel("slope θ [°]")
    for ax in axes[:, 0]:
        ax.set_ylabel("Fr = ū / √(g cosθ h)  (dashed: 2, Jeffreys)")
    fig.suptitle("long waves on the steady flows (depth-averaged reduction)")
    fig.tight_layout()
    fig.savefig(sys.argv[2], dpi=110)


if __name__ == "__main__":
    main()
