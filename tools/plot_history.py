#!/usr/bin/env python3
"""Draw a transient run's history.csv (gwflow run): velocities, discharge and energies in time.
usage: plot_history.py history.csv history.png [title]"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main():
    path, png = sys.argv[1], sys.argv[2]
    title = sys.argv[3] if len(sys.argv) > 3 else path
    with open(path) as f:
        rows = list(csv.DictReader(f))
    col = {k: [float(r[k]) for r in rows] for k in rows[0]}
    t = col["time"]
    fig, ax = plt.subplots(1, 3, figsize=(13, 3.8))
    ax[0].plot(t, col["surface_velocity"], label="surface $u_s$")
    ax[0].plot(t, col["mean_solid_velocity"], label="mean $u_s$")
    ax[0].set_ylabel("m/s")
    ax[0].legend()
    ax[1].plot(t, col["solid_discharge"], label="solid")
    ax[1].plot(t, col["fluid_discharge"], label="fluid")
    ax[1].set_ylabel("discharge [m²/s]")
    ax[1].legend()
    ax[2].semilogy(t, [max(v, 1e-300) for v in col["kinetic_energy"]], label="kinetic")
    ax[2].semilogy(t, [max(v, 1e-300) for v in col["fluctuation_energy"]], label="fluctuation")
    ax[2].set_ylabel("J/m²")
    ax[2].legend()
    for a in ax:
        a.set_xlabel("t [s]")
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(png, dpi=110)


if __name__ == "__main__":
    main()
