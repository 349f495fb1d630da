#!/usr/bin/env python3
"""The grid check of a stress sweep's steady flows (gwflow sweep --grid-check, sweep.csv): one panel
per bed and fluid, each steady case's relative change of the surface velocity when its flow is
carried from N to 2N cells (grid_change_fine; filled) and from N to N/2 (grid_change_coarse; open),
against its depth in grains h/d. A flow that did not carry is drawn on the upper edge (x).
usage: plot_grid_check.py sweep.csv out.png"""
import math
import sys

from sweep_panels import finish, panels, read_rows, title

TOP = 1.0  # where a flow that did not carry is drawn


def value(r, key):
    v = r[key]
    return float(v) if v not in ("", "nan") else math.nan


def main():
    fig, axes, per_panel = panels(read_rows(sys.argv[1], steady_only=True))
    for ax, bed, fluid, rs in per_panel:
        hd = [float(r["depth"]) / float(r["diameter"]) for r in rs]
        for key, style, label in (("grid_change_coarse", dict(facecolors="none", edgecolors="tab:blue"), "N → N/2"),
                                  ("grid_change_fine", dict(c="tab:red"), "N → 2N")):
            ok = [(x, value(r, key)) for x, r in zip(hd, rs) if not math.isnan(value(r, key))]
            miss = [x for x, r in zip(hd, rs) if math.isnan(value(r, key))]
            # An exact zero change would vanish on the log axis: drawn at the floor.
            ax.scatter([x for x, _ in ok], [max(c, 1e-7) for _, c in ok], s=12, label=f"{label} ({len(ok)})", **style)
            if miss:
                ax.scatter(miss, [TOP] * len(miss), s=16, marker="x",
                           c="tab:red" if key == "grid_change_fine" else "tab:blue",
                           label=f"{label}: did not carry ({len(miss)})")
        ax.axhline(1e-2, color="grey", lw=0.8, ls="--")  # 1 %
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_ylim(1e-7, 2.0)
        title(ax, bed, fluid, len(rs), "steady flows")
        ax.legend(fontsize=7, loc="lower right")
        ax.grid(alpha=0.3)
    finish(fig, axes, "depth in grains h/d", "|Δu_s| / u_s on the other grid", sys.argv[2],
           "Grid check of the stress sweep's steady flows (N = 100)", suptitle_size=11)


if __name__ == "__main__":
    main()
