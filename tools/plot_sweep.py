#!/usr/bin/env python3
"""Outcomes of a stress sweep (gwflow sweep's sweep.csv): one panel per bed and fluid, each case at
its yield ratio tan θ / sin φ (a dry column stands below 1) against its mean solid fraction α0,
coloured by the steady solver's outcome; cases also run through the transient are ringed by its
outcome.
usage: plot_sweep.py sweep.csv out.png"""
import math
import sys

from sweep_panels import finish, panels, read_rows, title

COLOURS = {"steady": "tab:green", "static": "tab:blue", "jammed_on_path": "tab:cyan",
           "accelerating": "tab:orange", "failed": "tab:red", "invalid": "black"}
RINGS = {"settled": "tab:green", "unsteady": "tab:purple", "accelerating": "tab:orange",
         "failed": "tab:red", "invalid": "black"}


def main():
    fig, axes, per_panel = panels(read_rows(sys.argv[1]))
    for ax, bed, fluid, rs in per_panel:
        counts = {}
        for outcome, colour in COLOURS.items():
            sel = [r for r in rs if r["outcome"] == outcome]
            counts[outcome] = len(sel)
            if not sel:
                continue
            x = [math.tan(math.radians(float(r["slope_deg"]))) / math.sin(math.radians(float(r["friction_angle_deg"])))
                 for r in sel]
            y = [float(r["mean_solid_fraction"]) for r in sel]
            ax.scatter(x, y, s=10, c=colour, label=f"{outcome} ({len(sel)})")
        for outcome, colour in RINGS.items():
            sel = [r for r in rs if r.get("transient_outcome") == outcome]
            if not sel:
                continue
            x = [math.tan(math.radians(float(r["slope_deg"]))) / math.sin(math.radians(float(r["friction_angle_deg"])))
                 for r in sel]
            y = [float(r["mean_solid_fraction"]) for r in sel]
            ax.scatter(x, y, s=60, facecolors="none", edgecolors=colour, linewidths=1.2,
                       label=f"transient: {outcome} ({len(sel)})")
        ax.axvline(1.0, color="grey", lw=0.8, ls="--")
        title(ax, bed, fluid, len(rs), "cases")
        ax.legend(fontsize=6.5, loc="upper right")
        ax.grid(alpha=0.3)
    finish(fig, axes, "tan θ / sin φ  (a dry column stands below 1)", "α0", sys.argv[2])


if __name__ == "__main__":
    main()
