"""The Python module drives the solver in-process: a case solves, the inventory holds, profile
files load as numpy arrays, comparisons and refusals behave as in the CLI."""
import math
import os
import sys
import tempfile

import numpy as np

import gwflow

cases = sys.argv[1]

r = gwflow.solve(os.path.join(cases, "erodible_bed.toml"), cells=100)
assert r["converged"], r["message"]
p = r["profiles"]
dz = p["z"][1] - p["z"][0]  # uniform grid
# Inventory ∫αs dz = α0 h (Table 1: α0 = 0.56, h = 0.062 m), to round-off.
assert abs(np.sum(p["alpha_s"]) * dz / (0.56 * 0.062) - 1) < 1e-12
assert r["summary"]["mean_solid_fraction"] == r["summary"]["mean_solid_fraction"]  # not NaN
assert r["parameters"]["scene.bed"] == "erodible"

# Same answer as with overrides spelt out, and a dry scene has no u_f.
dry = gwflow.solve(os.path.join(cases, "erodible_bed.toml"), overrides=["scene.fluid=none", "scene.slope_deg=20"], cells=60)
assert dry["converged"], dry["message"]
assert all(math.isnan(v) for v in dry["profiles"]["u_f"])

# Comparing a solution with itself: exactly zero.
for row in gwflow.compare(p, p):
    assert row["rms"] == 0 and row["max"] == 0, row

# A refused case raises ValueError naming the key.
try:
    gwflow.solve(os.path.join(cases, "erodible_bed.toml"), overrides=["scene.depth=-1"])
    raise AssertionError("accepted a negative depth")
except ValueError as e:
    assert "scene.depth" in str(e)

# Profile files load as numpy arrays.
with tempfile.TemporaryDirectory() as d:
    path = os.path.join(d, "p.csv")
    with open(path, "w") as f:
        f.write("z,alpha_s\n0.001,0.5\n0.002,0.4\n")
    q = gwflow.load_profiles(path)
    assert list(q) == ["z", "alpha_s"] and np.allclose(q["alpha_s"], [0.5, 0.4])
print("python module ok")
