#!/usr/bin/env python3
"""The collapse run by gwflow and by its OpenFOAM twin on the same closures (cases/plane2d/collapse_foam.sh):
the table of fronts and bed pressures at x = 2 cm (OUT/collapse_foam.md), the figure of both
against time (OUT/collapse_foam.png) and, where OUT/study/ holds the grid sequence over its first
0.2 s, each run's distance from the finest OpenFOAM grid against its wall time.
usage: collapse_twins.py OUT"""
import json
import os
import sys

from figure_style import plt, save  # tools/figure_style.py: the one look
from collapse_data import read_collapse


def at(times, values, t):
    for ti, v in zip(times, values):
        if abs(ti - t) < 1e-9:
            return v
    return float("nan")


def summary(folder):
    times, fronts, ptimes, probes = read_collapse(os.path.join(folder, "history.csv"), os.path.join(folder, "bed.csv"))
    p2 = probes[0.02]
    k = max(range(len(p2)), key=lambda i: p2[i] if p2[i] == p2[i] else -1e300)
    return times, fronts, ptimes, p2, (ptimes[k], p2[k])


def wall(folder):
    for name in ("summary.json", "foam.json"):
        path = os.path.join(folder, name)
        if os.path.exists(path):
            return json.load(open(path))["wall_time_s"]
    return float("nan")


def main():
    out = sys.argv[1]
    runs = [("gwflow run (closures.preset = openfoam)", os.path.join(out, "gwflow")), ("twoPhaseEulerFoam", os.path.join(out, "foam"))]
    marks = (0.1, 0.2, 0.4, 0.6)
    lines = ["| run | front at " + " / ".join(f"{t:g}" for t in marks) + " s [cm] | bed excess pressure at x = 2 cm: peak (at), at the end [Pa] | wall |",
             "|---|---|---|---|"]
    fig, ax = plt.subplots(1, 2, figsize=(11, 4.2), constrained_layout=True)
    for name, folder in runs:
        times, fronts, ptimes, p2, peak = summary(folder)
        lines.append(f"| {name} | " + " / ".join(f"{100 * at(times, fronts, t):.2f}" for t in marks)
                     + f" | {peak[1]:.0f} ({peak[0]:g} s), {p2[-1]:.0f} | {wall(folder):.0f} s |")
        ax[0].plot(times, [100 * f for f in fronts], marker=".", label=name)
        ax[1].plot(ptimes, p2, marker=".", label=name)
    ax[0].set_xlabel("t [s]")
    ax[0].set_ylabel("front position x_f [cm]")
    ax[0].set_title("Where is the front?")
    ax[1].axhline(0.0, color="0.6", lw=0.8)
    ax[1].set_xlabel("t [s]")
    ax[1].set_ylabel("excess pore pressure at the bed, x = 2 cm [Pa]")
    ax[1].set_title("Excess pore pressure at the bed (relative to the far wall's)")
    for a in ax:
        a.legend(fontsize=8)
    fig.suptitle("The dense column's collapse, gwflow against twoPhaseEulerFoam on the same closures and cells")
    save(fig, os.path.join(out, "collapse_foam.png"))
    study = os.path.join(out, "study")
    if os.path.isdir(study):
        grids = sorted({int(n.split("_")[1]) for n in os.listdir(study) if n.split("_")[0] in ("gwflow", "foam")})
        finest = os.path.join(study, f"foam_{grids[-1]}")
        ref_t, ref_f, ref_pt, ref_p2, ref_peak = summary(finest)
        lines += ["", f"Over the first 0.2 s, against twoPhaseEulerFoam on {grids[-1]} columns (front at 0.1 / 0.2 s "
                  f"{100 * at(ref_t, ref_f, 0.1):.2f} / {100 * at(ref_t, ref_f, 0.2):.2f} cm, pressure peak {ref_peak[1]:.0f} Pa):", "",
                  "| run | columns × cells | front at 0.1 / 0.2 s [cm] | its distance from the finest [cm] | pressure peak [Pa] (distance) | wall |",
                  "|---|---|---|---|---|---|"]
        for code in ("gwflow", "foam"):
            for nx in grids:
                folder = os.path.join(study, f"{code}_{nx}")
                if not os.path.exists(os.path.join(folder, "history.csv")) or folder == finest:
                    continue
                t, f, pt, p2, peak = summary(folder)
                f1, f2 = at(t, f, 0.1), at(t, f, 0.2)
                d1, d2 = f1 - at(ref_t, ref_f, 0.1), f2 - at(ref_t, ref_f, 0.2)
                lines.append(f"| {'gwflow' if code == 'gwflow' else 'twoPhaseEulerFoam'} | {nx} × {nx * 16 // 30} | {100 * f1:.2f} / {100 * f2:.2f} | "
                             f"{100 * d1:+.2f} / {100 * d2:+.2f} | {peak[1]:.0f} ({peak[1] - ref_peak[1]:+.0f}) | {wall(folder):.1f} s |")
        lines.append(f"| twoPhaseEulerFoam | {grids[-1]} × {grids[-1] * 16 // 30} (the reference) | | | | {wall(finest):.0f} s |")
    text = "\n".join(lines) + "\n"
    open(os.path.join(out, "collapse_foam.md"), "w").write(text)
    print(text)


if __name__ == "__main__":
    main()
