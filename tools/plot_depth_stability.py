#!/usr/bin/env python3
"""Depth-only stability of a stress sweep's steady flows (gwflow sweep's sweep.csv, depth_* columns):
one panel per bed and fluid, each steady case at its depth in grain diameters against its slope,
marked by the verdict of its depth-only spectrum (depth_stability in
continuum/include/gwflow/continuum/stability.hpp); a failure whose coarse start found a flow on a
coarser grid is drawn by that flow's verdict, with an open marker. An unstable flow whose leading
growth rate grows as the yield regularisation Ŝ_r sharpens (by at least 10^0.05, 12 %, from Ŝ_r to
Ŝ_r / √10: depth_sharper_growth_rate; exponent p ≥ 0.1 in rate ∝ Ŝ_r^-p) is the regularised plug's,
drawn apart from those whose rate is the flow's.
usage: plot_depth_stability.py sweep.csv out.png"""
import math
import sys

from sweep_panels import finish, panels, read_rows, title

STYLE = {"stable": ("tab:green", "o"), "unstable": ("tab:red", "^"), "unstable (the plug's)": ("tab:purple", "v"),
         "unresolved": ("tab:orange", "D"), "error": ("black", "s")}
LABEL = {"unstable": "unstable (the flow's)"}
PLUG_EXPONENT = 0.1  # p in rate ∝ Ŝ_r^-p, from the rates at Ŝ_r and Ŝ_r / √10


def regularisation_exponent(row):
    """p in rate ∝ Ŝ_r^-p; NaN where the sharper rate is not there."""
    try:
        rate, sharper = float(row["depth_max_growth_rate"]), float(row["depth_sharper_growth_rate"])
    except (KeyError, ValueError):
        return math.nan
    if not (rate > 0 and sharper > 0):
        return math.nan
    return math.log(sharper / rate) / math.log(math.sqrt(10.0))


def verdict_of(row):
    v = row["depth_verdict"]
    if v == "unstable" and regularisation_exponent(row) >= PLUG_EXPONENT:
        return "unstable (the plug's)"
    return v


def main():
    rows = [r for r in read_rows(sys.argv[1]) if r["depth_verdict"]]
    fig, axes, per_panel = panels(rows)
    for ax, bed, fluid, rs in per_panel:
        steady = [r for r in rs if r["outcome"] == "steady"]
        for verdict, (colour, marker) in STYLE.items():
            for failed in (False, True):
                sel = [r for r in rs if verdict_of(r) == verdict and (r["outcome"] == "failed") == failed]
                if not sel:
                    continue
                name = LABEL.get(verdict, verdict)
                label = (f"failed; its coarse flow {name} ({len(sel)})" if failed else f"{name} ({len(sel)})")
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
