#!/usr/bin/env python3
"""Draw a granular column's collapse (gwflow run, domain.initial = "column"): the front's position
(history.csv's front_position: where the columns' grain inventory falls through 1 % of the
column's) and the bed's excess pore pressure at x = 2 and 3 cm against time (bed.csv). The excess
pressure is the bed's p_f_excess relative to the last column's (the far wall's, where the fluid is
nearly at rest), linearly between column centres.
usage: plot_collapse.py history.csv bed.csv collapse.png title column_length"""
import csv
import sys
from collections import defaultdict

from figure_style import plt, save  # noqa: E402  (tools/figure_style.py: the one look)


def read_collapse(history, bed, probe_x=(0.02, 0.03)):
    """history.csv's times and fronts, and bed.csv's excess pore pressure at each probe_x against
    time (relative to the last column's, linearly between column centres): (times, fronts,
    probe_times, {x: values})."""
    rows = list(csv.DictReader(open(history)))
    times = [float(r["time"]) for r in rows]
    fronts = [float(r["front_position"]) for r in rows]
    by_time = defaultdict(list)
    for r in csv.DictReader(open(bed)):
        by_time[float(r["time"])].append((float(r["x"]), float(r["bed_excess_pressure"])))
    probe_times = sorted(by_time)
    probes = {x: [] for x in probe_x}
    for t in probe_times:
        columns = sorted(by_time[t])
        far = columns[-1][1]
        for xp in probes:
            value = float("nan")
            for (xa, pa), (xb, pb) in zip(columns, columns[1:]):
                if xa <= xp <= xb:
                    value = pa + (pb - pa) * (xp - xa) / (xb - xa) - far
                    break
            probes[xp].append(value)
    return times, fronts, probe_times, probes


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
