#!/usr/bin/env python3
"""The DEM plane-shear cells solved as the continuum's plane shear between walls, for one
calibrated closure set: for each run of POINTS.csv (tools/shear_points.py's rows: the DEM series'
columns, and the restitution and contact friction the set gives those grains), a case
(scene.kind = "plane_shear") with the set's grains, friction and closures from CALIBRATED.toml, the
cell's gap, wall speed and nominal solid fraction (volume control), Johnson–Jackson walls of
specularity PSI and the run's restitution, and no gravity; `gwflow solve` on it; and OUT/walled.csv:
the DEM's columns beside the model's walls and bulk (summary.json's "plane_shear"). Unlike the
homogeneous limit (gwflow shear at the DEM's own αs and γ̇), the walls here set the bulk's shear
rate and solid fraction too: they are predicted, not given.
usage: plane_shear_twins.py GWFLOW CALIBRATED.toml POINTS.csv GAP_M WALL_SPEED PSI OUT"""
import csv
import json
import math
import os
import subprocess
import sys
import tomllib

CHUTE_ONLY = {("scene", "bed"), ("scene", "slope_deg"), ("scene", "channel_width"), ("scene", "gravity"),
              ("grains", "sidewall_friction"), ("transient", "changes")}


def toml_value(v):
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, str):
        return json.dumps(v)
    if isinstance(v, float) and math.isinf(v):
        return "inf" if v > 0 else "-inf"
    return repr(v)


def write_case(path, tables):
    with open(path, "w") as f:
        for name, keys in tables.items():
            f.write(f"[{name}]\n")
            for k, v in keys.items():
                f.write(f"{k} = {toml_value(v)}\n")
            f.write("\n")


def main():
    gwflow, calibrated, points, gap, speed, psi, out = sys.argv[1:8]
    gap, speed, psi = float(gap), float(speed), float(psi)
    base = tomllib.load(open(calibrated, "rb"))
    os.makedirs(out, exist_ok=True)
    rows = list(csv.DictReader(open(points)))
    results = []
    for k, r in enumerate(rows):
        tables = {name: {key: v for key, v in keys.items() if (name, key) not in CHUTE_ONLY}
                  for name, keys in base.items() if isinstance(keys, dict)}
        tables["scene"].update({"kind": "plane_shear", "depth": gap,
                                "mean_solid_fraction": float(r["solid_fraction_nominal"])})
        tables["scene"]["name"] = f"twin_{k}"
        tables["shear"] = {"wall_speed": speed, "control": "volume"}
        tables.setdefault("grains", {})["restitution_dry"] = float(r["grains.restitution_dry"])
        if "contact_friction" in tables["grains"]:
            tables["grains"]["contact_friction"] = float(r["grains.contact_friction"])
        tables["wall"] = {"specularity": psi, "restitution": float(r["restitution"])}
        tables.setdefault("numerics", {})["cells"] = 100
        case = os.path.join(out, f"twin_{k}.toml")
        write_case(case, tables)
        run = subprocess.run([gwflow, "solve", case, "--out", os.path.join(out, f"twin_{k}"), "--no-plot"],
                             capture_output=True, text=True)
        summary_path = os.path.join(out, f"twin_{k}", "summary.json")
        summary = json.load(open(summary_path)) if os.path.exists(summary_path) else {}
        p = summary.get("plane_shear", {}) if summary.get("converged") else {}
        row = dict(r)
        row["model_converged"] = "true" if p else "false"
        for key, name in (("bulk_solid_fraction", "model_solid_fraction"), ("bulk_shear_rate_1_s", "model_shear_rate"),
                          ("normal_stress_Pa", "model_normal_stress"), ("shear_stress_Pa", "model_shear_stress"),
                          ("stress_ratio", "model_stress_ratio"), ("bulk_granular_temperature_m2_s2", "model_granular_temperature"),
                          ("lower_wall_slip_m_s", "model_wall_slip")):
            v = p.get(key)
            row[name] = "" if v is None else f"{v:.6g}"
        if not p:
            print(f"twin_{k} (αs {r['solid_fraction_nominal']}, e {r['restitution']}): no steady state: "
                  f"{(run.stderr or run.stdout).strip().splitlines()[0] if (run.stderr or run.stdout).strip() else 'no output'}")
        results.append(row)
    with open(os.path.join(out, "walled.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(results[0]), lineterminator="\n")
        w.writeheader()
        w.writerows(results)
    print(f"wrote {os.path.join(out, 'walled.csv')} ({sum(r['model_converged'] == 'true' for r in results)} of {len(results)} solved)")


if __name__ == "__main__":
    main()
