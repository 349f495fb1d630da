#!/usr/bin/env bash
# Issue 7: twoPhaseEulerFoam (gwflow foam) and gwflow's closures.preset = "openfoam" on the same
# grid agree: RMS(αs) ≤ 0.005, RMS(u_s)/u_surface ≤ 1 %, RMS(Θ)/mean(Θ) ≤ 5 % (the issue's
# targets). Why these hold with margin: both codes solve the same equations with second-order
# finite volumes on the same cells, and their difference is a discretisation difference — it fell
# 10–12× from 16 to 62 cells, (62/16)² = 15 (measured on the rigid case) — plus OpenFOAM's
# unfinished transient, bounded by its steady criterion (max |Δu_s| over a 0.5 s chunk < 1e-3
# max |u_s|). Measured: 16 cells 2.2e-3 / 0.61 % / 1.7 %; 62 cells 1.8e-4 / 0.065 % / 0.17 %.
#   quick (default suite, ~50 s): the rigid case on 16 cells (Δt = 5e-4 s, stable there), and a
#         small (x, z) box's twin (below).
#   long  (ctest -L long): both Table 1 cases on 62 cells, and the rigid one with JohnsonJacksonSchaeffer
#         friction. The erodible run is stopped at 20 s
#         whether or not it meets the criterion: it keeps a ~2 % oscillation of max u_s (docs/validation.md),
#         and its mean over the last 3.5 s is compared.
set -eu
gwflow=$1; cases=$2; mode=${3:-quick}
command -v twoPhaseEulerFoam > /dev/null || { echo "twoPhaseEulerFoam missing: run setup.sh"; exit 1; }
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
twin=()  # --set options both twins take (a closure OpenFOAM has too)
agree() {  # name, gwflow case, cells, steady|oscillating, foam options...
  local name=$1 file=$2 cells=$3 kind=$4; shift 4
  set +e; "$gwflow" foam "$cases/$file" "${twin[@]}" --cells "$cells" --out "$tmp/$name.foam" "$@" > "$tmp/$name.foam.log" 2>&1; local rc=$?; set -e
  # Status 1 is "ran to --until without meeting the steady criterion": expected of the oscillating run.
  if [ $rc -ne 0 ] && ! { [ "$kind" = oscillating ] && [ $rc -eq 1 ] && [ -s "$tmp/$name.foam/profiles.csv" ]; }; then
    cat "$tmp/$name.foam.log"; echo "$name: gwflow foam failed ($rc)"; exit 1
  fi
  # Its three files committed together, nothing staged left behind.
  for f in steady.csv profiles.csv foam.json; do [ -s "$tmp/$name.foam/$f" ] || { echo "$name: no $f"; exit 1; }; done
  "$gwflow" keys --check foam "$tmp/$name.foam/foam.json" > /dev/null || { "$gwflow" keys --check foam "$tmp/$name.foam/foam.json"; exit 1; }
  ! ls -A "$tmp/$name.foam" | grep -q '^\.partial-' || { echo "$name: a staged file left"; exit 1; }
  "$gwflow" solve "$cases/$file" --set closures.preset=openfoam "${twin[@]}" --set numerics.grid=uniform \
    --set numerics.cells="$cells" --out "$tmp/$name.gw" > /dev/null
  # Same cell centres in both files (uniform grid, same N): compare row by row.
  paste -d, "$tmp/$name.foam/profiles.csv" "$tmp/$name.gw/profiles.csv" | awk -F, -v name="$name" '
    NR == 1 { next }
    { if ($1 != $6 && ($1 - $6 > 1e-9 || $6 - $1 > 1e-9)) { print name ": z differs", $1, $6; bad = 1 }
      n++; da += ($2 - $7)^2; du += ($3 - $8)^2; dt += ($5 - $10)^2; st += $10; us = $8 }
    END { ra = sqrt(da / n); ru = sqrt(du / n) / us; rt = sqrt(dt / n) / (st / n)
          printf "%s: RMS(alpha_s) %.3g, RMS(u_s)/u_surface %.3g, RMS(theta)/mean(theta) %.3g\n", name, ra, ru, rt
          exit (bad || ra > 0.005 || ru > 0.01 || rt > 0.05) }'
}
if [ "$mode" = long ]; then
  agree rigid rigid_bed.toml 62 steady --until 60
  # The erodible twin keeps oscillating (max u_s 0.421–0.438 m/s with a 3.5 s period, measured to
  # 20 s): compared as its mean over the last period.
  agree erodible erodible_bed.toml 62 oscillating --until 20 --average 3.5
  # OpenFOAM's JohnsonJacksonSchaeffer frictional model against gwflow's johnson_jackson_schaeffer.
  twin=(--set closures.frictional_stress=johnson_jackson_schaeffer)
  agree rigid_schaeffer rigid_bed.toml 62 steady --until 60
  twin=()
else
  # The (x, z) box's twin: the dense column's collapse on a coarse box (12 × 8 cells, the column
  # three columns long), 0.1 s, twoPhaseEulerFoam against gwflow run with the same closures. Both
  # move the same grains (OpenFOAM's volume kept to 1e-6), and their fronts' run-outs past the
  # column agree within 5 % (measured 1.1 %: 3.63 against 3.67 cm; both first- to second-order
  # schemes on 2.5 cm columns) and their bed pressures' peaks at x = 2 cm within 25 % (measured 16 %:
  # 201 against 237 Pa; the probe lies between column centres 2.5 cm apart).
  box=(--set closures.preset=openfoam --set domain.cells_x=12 --set numerics.cells=8 --set domain.column_length=0.075 --until 0.1)
  "$gwflow" foam "$cases/plane2d/collapse_dense.toml" "${box[@]}" --time-step 4e-4 --out "$tmp/box.foam" > "$tmp/box.foam.log" 2>&1 ||
    { cat "$tmp/box.foam.log"; echo "FAIL: the box's twin"; exit 1; }
  "$gwflow" keys --check foam "$tmp/box.foam/foam.json" > /dev/null || { "$gwflow" keys --check foam "$tmp/box.foam/foam.json"; exit 1; }
  "$gwflow" run "$cases/plane2d/collapse_dense.toml" "${box[@]}" --no-plot --out "$tmp/box.gw" > /dev/null
  /usr/bin/python3 - "$tmp/box.foam" "$tmp/box.gw" "$cases/../tools" <<'PY'
import csv, sys
sys.path.insert(0, sys.argv[3])
from collapse_data import read_collapse  # the probes as tools/plot_collapse.py draws them
def read(d):
    _, _, _, probes = read_collapse(f"{d}/history.csv", f"{d}/bed.csv")
    return list(csv.DictReader(open(f"{d}/history.csv"))), max(v for v in probes[0.02] if v == v)
(foam, p_foam), (gw, p_gw) = read(sys.argv[1]), read(sys.argv[2])
volumes = [float(r["solid_volume"]) for r in foam]
assert max(volumes) - min(volumes) <= 1e-6 * volumes[0], volumes
assert abs(float(foam[-1]["time"]) - 0.1) < 1e-9 and abs(float(gw[-1]["time"]) - 0.1) < 1e-9, (foam[-1], gw[-1])
run_foam, run_gw = float(foam[-1]["front_position"]) - 0.075, float(gw[-1]["front_position"]) - 0.075
print(f"box twin: run-out {100 * run_foam:.3f} (OpenFOAM) against {100 * run_gw:.3f} cm (gwflow); bed pressure peak at 2 cm "
      f"{p_foam:.0f} against {p_gw:.0f} Pa")
assert abs(run_foam - run_gw) <= 0.05 * run_gw, (run_foam, run_gw)
assert abs(p_foam - p_gw) <= 0.25 * p_gw, (p_foam, p_gw)
PY
  agree rigid16 rigid_bed.toml 16 steady --time-step 5e-4 --until 10 -v
  # -v: each chunk's last time step from twoPhaseEulerFoam's own log.
  grep -q "twoPhaseEulerFoam: Time = " "$tmp/rigid16.foam.log" && grep -q "twoPhaseEulerFoam: ExecutionTime" "$tmp/rigid16.foam.log" ||
    { echo "FAIL: gwflow foam -v printed no solver log"; exit 1; }
  # Stopping gwflow foam stops OpenFOAM too: no twoPhaseEulerFoam left working in the case folder.
  "$gwflow" foam "$cases/rigid_bed.toml" --cells 16 --time-step 5e-4 --until 10 --out "$tmp/kill" > /dev/null 2>&1 &
  parent=$!
  in_case() { for p in $(pgrep -f '^twoPhaseEulerFoam'); do readlink "/proc/$p/cwd"; done 2>/dev/null | grep -c "^$tmp/kill" || true; }
  for _ in $(seq 100); do [ "$(in_case)" -gt 0 ] && break; sleep 0.1; done
  test "$(in_case)" -gt 0
  kill -TERM "$parent"; wait "$parent" || true
  for _ in $(seq 50); do [ "$(in_case)" -eq 0 ] && break; sleep 0.1; done
  test "$(in_case)" -eq 0
fi
echo "foam agreement ok"
