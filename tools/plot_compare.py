#!/usr/bin/env python3
"""Side-by-side profiles of two profile files (A dashed, reference B solid), one panel per field.
usage: plot_compare.py A.csv B.csv out.png"""
import csv
import math
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read(path):
    rows = list(csv.DictReader(open(path)))
    return {k: [float(r[k]) if r[k] != "" else math.nan for r in rows] for k in rows[0]}


def main():
    a, b = read(sys.argv[1]), read(sys.argv[2])
    fields = [f for f in ("alpha_s", "u_s", "u_f", "theta", "p_s") if f in a and f in b]
    fig, ax = plt.subplots(1, len(fields), figsize=(3.2 * len(fields), 4.2), sharey=True)
    for axis, f in zip(ax, fields):
        axis.plot(b[f], [z * 1e3 for z in b["z"]], "k-", label="B " + sys.argv[2].split("/")[-2:][0])
        axis.plot(a[f], [z * 1e3 for z in a["z"]], "r--", label="A " + sys.argv[1].split("/")[-2:][0])
        axis.set_xlabel(f)
        axis.grid(alpha=0.3)
    ax[0].set_ylabel("z [mm]")
    ax[0].legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(sys.argv[3], dpi=110)


if __name__ == "__main__":
    main()
