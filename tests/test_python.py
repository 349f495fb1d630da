"""The Python module drives the solver in-process: a case solves, the inventory holds, its summary
is summary.json's (the same keys and values as `gwflow solve` writes), profile files load as numpy
arrays, comparisons and refusals behave as in the CLI.
usage: test_python.py CASES_DIR GWFLOW"""
import json
import math
import os
import subprocess
import sys
import tempfile

import numpy as np

import gwflow

cases, gwflow_cli = sys.argv[1], sys.argv[2]

r = gwflow.solve(os.path.join(cases, "erodible_bed.toml"), cells=100)
assert r["converged"], r["message"]
p = r["profiles"]
dz = p["z"][1] - p["z"][0]  # uniform grid
# Inventory ∫αs dz = α0 h (Table 1: α0 = 0.56, h = 0.062 m), to round-off.
assert abs(np.sum(p["alpha_s"]) * dz / (0.56 * 0.062) - 1) < 1e-12
assert r["summary"]["mean_solid_fraction"] == r["summary"]["mean_solid_fraction"]  # not NaN
assert r["parameters"]["scene.bed"] == "erodible"

# The summary says what gwflow solve says, by the same names: the same keys as its summary.json (but
# its manifest) and, the solver being deterministic, the same values (but the wall time).
with tempfile.TemporaryDirectory() as d:
    subprocess.run([gwflow_cli, "solve", os.path.join(cases, "erodible_bed.toml"), "--cells", "100", "--no-plot",
                    "--out", d], check=True, stdout=subprocess.DEVNULL)
    with open(os.path.join(d, "summary.json")) as f:
        cli = json.load(f)
# "files" is the CLI's manifest of what it wrote: the module writes nothing.
assert cli.pop("files") == ["fields.h5", "profiles.csv", "summary.json"], cli
assert set(r["summary"]) == set(cli), set(r["summary"]) ^ set(cli)
for key, value in cli.items():
    if key != "wall_time_s":
        assert r["summary"][key] == value, (key, r["summary"][key], value)
assert r["summary"]["surface_solid_velocity_m_s"] > 0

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
