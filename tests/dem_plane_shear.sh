#!/usr/bin/env bash
# The plane-shear cell as a user runs it (cases/dem/plane_shear/cell.toml, dry):
#  1. volume control: without gravity the steady momentum balance is ∂σ_xz/∂z = 0, so the shear
#     stress gwflow cg coarse-grains from the contacts and velocities is uniform across the gap
#     and equal to the shear stress the grains put on the top wall (its force from LIGGGHTS over
#     the frames, in run.json): every cell more than 2 d from the walls within 3 combined standard
#     errors, and likewise the normal stress σ_zz against the wall's;
#  2. pressure control: the top wall finds a gap where the grains carry the load, so the measured
#     normal stress on it matches shear.normal_stress within 3 standard errors and 2 %.
set -eu
gwflow=$1; cases=$2
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
"$gwflow" dem "$cases/dem/plane_shear/cell.toml" --out "$tmp/volume" --no-plot > "$tmp/volume.log" 2>&1 || { cat "$tmp/volume.log"; exit 1; }
"$gwflow" cg "$tmp/volume" --out "$tmp/cg" --no-plot > "$tmp/cg.log" 2>&1 || { cat "$tmp/cg.log"; exit 1; }
/usr/bin/python3 - "$tmp/volume/run.json" "$tmp/cg/profiles.csv" <<'PY'
import csv, json, sys
run = json.load(open(sys.argv[1])); m = run["shear"]; d = run["grains"]["diameters"][0]
rows = list(csv.DictReader(open(sys.argv[2])))
lo, hi = m["bottom_wall_top"] + 2 * d, m["bottom_wall_top"] + m["gap"] - 2 * d
mid = [r for r in rows if lo <= float(r["z"]) <= hi]
assert len(mid) >= 10, len(mid)
for name, sign, wall, wall_se in (("sigma_xz", -1, m["wall_shear_stress"], m["wall_shear_stress_se"]),
                                  ("sigma_zz", 1, m["wall_normal_stress"], m["wall_normal_stress_se"])):
    worst = max(abs(sign * float(r[name]) - wall) / (float(r[name + "_se"]) ** 2 + wall_se ** 2) ** 0.5 for r in mid)
    mean = sum(sign * float(r[name]) for r in mid) / len(mid)
    print(f"{name}: cg across the gap {mean:.4g} Pa (worst cell {worst:.2f} σ from the wall), top wall {wall:.4g} ± {wall_se:.2g} Pa")
    assert wall > 0 and worst < 3, (name, worst)
PY
"$gwflow" dem "$cases/dem/plane_shear/cell.toml" --set 'shear.control="pressure"' --set shear.normal_stress=10 --out "$tmp/pressure" \
  --no-plot > "$tmp/pressure.log" 2>&1 || { cat "$tmp/pressure.log"; exit 1; }
/usr/bin/python3 - "$tmp/pressure/run.json" <<'PY'
import json, sys
m = json.load(open(sys.argv[1]))["shear"]
s, se = m["wall_normal_stress"], m["wall_normal_stress_se"]
print(f"pressure control: normal stress {s:.4g} ± {se:.2g} Pa under a load of 10 Pa, gap {m['gap'] * 1e3:.3f} mm")
assert abs(s - 10) < 3 * se and abs(s - 10) < 0.2, (s, se)
PY
