#!/usr/bin/env python3
"""A collapse's history.csv and bed.csv (gwflow run on an (x, z) column start, or gwflow foam's twin
of it) read into the front and the bed pressure probes; no plotting here, so the tests and the
comparisons read the files the way tools/plot_collapse.py draws them."""
import csv
from collections import defaultdict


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
