#!/usr/bin/env python3
"""Draw a granular column's collapse (gwflow run, domain.initial = "column"): the front's position
(history.csv's front_position: where the columns' grain inventory falls through 1 % of the
column's) and the bed's excess pore pressure at x = 2 and 3 cm against time (bed.csv). The excess
pressure is the bed's p_f_excess relative to the last column's (the far wall's, where the fluid is
nearly at rest), linearly between column centres.
usage: plot_collapse.py history.csv bed.csv collapse.png title column_length"""
import sys

from collapse_data import read_collapse  # noqa: E402  (history.csv and bed.csv, as gwflow run and gwflow foam write them)
from figure_style import plt, save  # noqa: E402  (tools/figure_style.py: the one look)


def main():
    history, bed, png, title, length = sys.argv[1], sys.argv[2], sys.argv[3], sys.argv[4], float(sys.argv[5])
    times, fronts, probe_times, probes = read_collapse(history, bed)
    fig, ax = plt.subplots(1, 2, figsize=(11, 4.2), constrained_layout=True)
    ax[0].plot(times, [100 * f for f in fronts], marker=".")
    ax[0].axhline(100 * length, color="0.6", lw=0.8, ls="--", label="the column's length at the start")
    ax[0].set_xlabel("t [s]")
    ax[0].set_ylabel("front position x_f [cm]")
    ax[0].set_title("Where is the front?")
    ax[0].legend(fontsize=8)
    for xp, v in probes.items():
        ax[1].plot(probe_times, v, marker=".", label=f"x = {100 * xp:g} cm")
    ax[1].axhline(0.0, color="0.6", lw=0.8)
    ax[1].set_xlabel("t [s]")
    ax[1].set_ylabel("excess pore pressure at the bed [Pa]")
    ax[1].set_title("Excess pore pressure at the bed (relative to the far wall's)")
    ax[1].legend(fontsize=8)
    fig.suptitle(title)
    save(fig, png)


if __name__ == "__main__":
    main()
