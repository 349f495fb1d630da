#!/usr/bin/env python3
"""Draw gwflow stability's output: the spectrum near the origin and the leading modes' shapes.
usage: plot_stability.py OUT_DIR [title]   (reads spectrum.csv, modes.csv; writes stability.png)"""
import csv
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main():
    out = sys.argv[1]
    title = sys.argv[2] if len(sys.argv) > 2 else out
    with open(os.path.join(out, "spectrum.csv")) as f:
        spec = [(float(r["growth_rate"]), float(r["angular_frequency"])) for r in csv.DictReader(f)]
    with open(os.path.join(out, "modes.csv")) as f:
        rows = list(csv.DictReader(f))
    modes = {k: [float(r[k]) if r[k] != "" else math.nan for r in rows] for k in rows[0]}
    info = json.load(open(os.path.join(out, "stability.json")))
    z = [v * 1e3 for v in modes["z"]]
    long_wave = os.path.join(out, "long_wave.csv")
    has_long = os.path.exists(long_wave) and "error" not in info.get("long_wave", {"error": 1})
    fig, ax = plt.subplots(1, 5 if has_long else 4, figsize=(19 if has_long else 15, 4))
    lead = [s for s in spec[:60]]
    ax[0].scatter([s[0] for s in lead], [s[1] for s in lead], s=12)
    ax[0].axvline(0, color="k", lw=0.6)
    ax[0].set_xlabel("growth rate Re λ [1/s]")
    ax[0].set_ylabel("Im λ [1/s]")
    ax[0].set_title(f"60 leading of {len(spec)} eigenvalues")
    for m, a in zip(range(3), ax[1:]):
        rate = info["modes"][m]
        for field, label in [("d_alpha_s", "δαs"), ("d_u_s", "δu_s"), ("d_u_f", "δu_f"), ("d_log_theta", "δ ln Θ")]:
            key = f"mode{m}_{field}"
            if key in modes and any(not math.isnan(v) for v in modes[key]):
                a.plot(modes[key], z, label=label)
        a.set_title(f"mode {m}: λ = {rate['growth_rate_1_s']:.3g} {rate['angular_frequency_1_s']:+.3g}i")
        a.set_xlabel("shape (each field scaled to max 1)")
        a.set_ylabel("z [mm]")
        a.legend(fontsize=7)
    if has_long:
        with open(long_wave) as f:
            lw = list(csv.DictReader(f))
        kh = [float(r["kh"]) for r in lw]
        branches = sorted({k.split("_")[2] for k in lw[0] if k.startswith("growth_rate_")})
        for b in branches:
            ax[4].plot(kh, [float(r[f"growth_rate_{b}_1_s"]) for r in lw], label=f"branch {b}")
        ax[4].set_xscale("log")
        ax[4].set_yscale("symlog", linthresh=1e-3)
        ax[4].axhline(0, color="k", lw=0.6)
        lwi = info["long_wave"]
        verdict = lwi.get("verdict", "unstable" if lwi["unstable"] else "stable")
        ax[4].set_title(f"long waves (depth-averaged): Fr = {lwi['froude']:.2f}, {verdict}")
        ax[4].set_xlabel("k h")
        ax[4].set_ylabel("Re λ [1/s]")
        ax[4].legend(fontsize=7)
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "stability.png"), dpi=110)


if __name__ == "__main__":
    main()
