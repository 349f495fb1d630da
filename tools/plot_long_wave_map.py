#!/usr/bin/env python3
"""Long-wave (roll-wave) verdicts of a stress sweep's steady flows (gwflow sweep's sweep.csv):
one panel per bed and fluid, each steady case at its slope against its Froude number, marked by the
depth-averaged reduction's verdict (continuum/include/gwflow/continuum/long_wave.hpp).
usage: plot_long_wave_map.py sweep.csv out.png"""
import sys

from sweep_panels import finish, panels, read_rows, title

STYLE = {"stable": ("tab:green", "o"), "unstable": ("tab:red", "^"),
         "ill-posed": ("tab:purple", "x"), "error": ("black", "s")}


def main():
    fig, axes, per_panel = panels(read_rows(sys.argv[1], steady_only=True))
    for ax, bed, fluid, rs in per_panel:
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
        title(ax, bed, fluid, len(rs), "steady flows")
        ax.legend(fontsize=7, loc="lower right")
        ax.grid(alpha=0.3)
    finish(fig, axes, "slope θ [°]", "Fr = ū / √(g cosθ h)  (dashed: 2, Jeffreys)", sys.argv[2],
           "long waves on the steady flows (depth-averaged reduction)")


if __name__ == "__main__":
    main()
