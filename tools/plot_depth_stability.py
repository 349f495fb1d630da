#!/usr/bin/env python3
"""Depth-only stability of a stress sweep's steady flows (gwflow sweep's sweep.csv, depth_* columns):
one panel per bed and fluid, each steady case at its depth in grain diameters against its slope,
marked by the verdict of its depth-only spectrum (depth_stability in
continuum/include/gwflow/continuum/stability.hpp); a failure whose coarse start found a flow on a
coarser grid is drawn by that flow's verdict, with an open marker.
usage: plot_depth_stability.py sweep.csv out.png"""
import sys

from sweep_panels import finish, panels, read_rows, title

STYLE = {"stable": ("tab:green", "o"), "unstable": ("tab:red", "^"), "unresolved": ("tab:orange", "D"),
         "error": ("black", "s")}


def main():
    rows = [r for r in read_rows(sys.argv[1]) if r["depth_verdict"]]
    fig, axes, per_panel = panels(rows)
    for ax, bed, fluid, rs in per_panel:
        steady = [r for r in rs if r["outcome"] == "steady"]
        for verdict, (colour, marker) in STYLE.items():
            for failed in (False, True):
                sel = [r for r in rs if r["depth_verdict"] == verdict and (r["outcome"] == "failed") == failed]
                if not sel:
                    continue
                label = (f"failed; its coarse flow {verdict} ({len(sel)})" if failed else f"{verdict} ({len(sel)})")
                ax.scatter([float(r["depth"]) / float(r["diameter"]) for r in sel],
                           [float(r["slope_deg"]) for r in sel], s=40 if failed else 14,
                           facecolors="none" if failed else colour, edgecolors=colour, marker=marker, label=label)
        ax.set_xscale("log")
        title(ax, bed, fluid, len(steady), "steady flows")
        if ax.get_legend_handles_labels()[0]:
            ax.legend(fontsize=7, loc="upper right")
        ax.grid(alpha=0.3)
    finish(fig, axes, "h / d", "slope θ [°]", sys.argv[2], "depth-only spectrum of the steady flows")


if __name__ == "__main__":
    main()
