#!/usr/bin/env python3
"""Draw closures.csv: each closure (with the case's and the fitted constant) against the measured
(coarse-grained) value, depth by depth. usage: plot_closures.py closures.csv closures.png"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

LABELS = {"pressure": ("$p_s$ [Pa]", "Eq. 10 + 19"), "shear_stress": (r"$\tau$ [Pa]", "Eqs. 15-18"),
          "theta_budget": (r"$\tau\dot\gamma$ [W/m$^3$]", "Eq. 12: J - conduction")}


def main():
    rows = list(csv.DictReader(open(sys.argv[1])))
    names = list(dict.fromkeys(r["closure"] for r in rows))
    fig, ax = plt.subplots(1, len(names), figsize=(4.3 * len(names), 4.2))
    for a, n in zip(ax, names):
        rs = [r for r in rows if r["closure"] == n]
        m = [float(r["measured"]) for r in rs]
        e = [float(r["measured_se"]) for r in rs]
        a.errorbar(m, [float(r["closure_case"]) for r in rs], xerr=e, fmt="ko", ms=3, label="case constants")
        a.plot(m, [float(r["closure_fitted"]) for r in rs], "rs", ms=3, label="fitted constant")
        lo, hi = min(m), max(m)
        a.plot([lo, hi], [lo, hi], "b--", lw=1, label="closure = measured")
        a.set_xlabel("measured " + LABELS.get(n, (n, ""))[0])
        a.set_ylabel("closure, " + LABELS.get(n, ("", n))[1])
        a.set_xscale("log")
        a.set_yscale("log")
        a.grid(alpha=0.3)
        a.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(sys.argv[2], dpi=110)


if __name__ == "__main__":
    main()
