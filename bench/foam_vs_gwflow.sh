#!/usr/bin/env bash
# OpenFOAM (twoPhaseEulerFoam, gwflow foam) against gwflow with closures.preset = openfoam on the
# same case and grid (issue 7): wall time to a steady state, and the error of each against a
# grid-converged gwflow solution (the same closures, N = 3200 uniform cells).
#   bash bench/foam_vs_gwflow.sh [CASE.toml] [CELLS] [OUT_DIR]      (~3 min for the rigid case)
# Writes OUT_DIR/foam_benchmark.csv: method, wall_s (the command, start to finish, without plots),
# solver_s (the solver's own time: OpenFOAM's runs with their start-ups; gwflow's summary),
# rms_alpha_s, rms_u_s_rel, rms_theta_rel (RMS over the depth against the reference; u_s relative
# to the reference's surface velocity, Θ to its mean). One run each: quote ratios, not times.
set -eu
here=$(cd "$(dirname "$0")/.." && pwd)
gwflow=${GWFLOW:-$here/build/app/gwflow}
case_file=${1:-$here/cases/rigid_bed.toml}; cells=${2:-62}; out=${3:-$here/docs/data}
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
preset=(--set closures.preset=openfoam --set numerics.grid=uniform)
now() { date +%s.%N; }
"$gwflow" solve "$case_file" "${preset[@]}" --set numerics.cells=3200 --out "$tmp/ref" > /dev/null
t0=$(now); "$gwflow" foam "$case_file" --cells "$cells" --until 60 --out "$tmp/foam" > "$tmp/foam.log"; t1=$(now)
"$gwflow" solve "$case_file" "${preset[@]}" --set numerics.cells="$cells" --no-plot --out "$tmp/steady" > /dev/null; t2=$(now)
"$gwflow" run "$case_file" "${preset[@]}" --set numerics.cells="$cells" --set transient.until=60 \
  --set transient.steady_tolerance=1e-6 --no-plot --out "$tmp/run" > "$tmp/run.log"; t3=$(now)
json() { /usr/bin/python3 -c "import json,sys; print(json.load(open(sys.argv[1]))[sys.argv[2]])" "$@"; }
foam_s=$(json "$tmp/foam/foam.json" wall_time_s); steady_s=$(json "$tmp/steady/summary.json" wall_time_s)
run_s=$(sed -n 's/.*, \([0-9.e+-]*\) s wall.*/\1/p' "$tmp/run.log" | tail -1)
# The error of profiles A against the reference, interpolated linearly in z onto A's points.
error_of() {
  /usr/bin/python3 - "$1" "$tmp/ref/profiles.csv" <<'PY'
import csv, sys
import numpy as np
def load(p):
    rows = list(csv.DictReader(open(p)))
    return {k: np.array([float(r[k]) for r in rows]) for k in ("z", "alpha_s", "u_s", "theta")}
a, r = load(sys.argv[1]), load(sys.argv[2])
ref = {k: np.interp(a["z"], r["z"], r[k]) for k in ("alpha_s", "u_s", "theta")}
rms = lambda k: float(np.sqrt(np.mean((a[k] - ref[k]) ** 2)))
print(f"{rms('alpha_s'):.4g},{rms('u_s') / ref['u_s'][-1]:.4g},{rms('theta') / ref['theta'].mean():.4g}")
PY
}
mkdir -p "$out"
{
  echo "method,wall_s,solver_s,rms_alpha_s,rms_u_s_rel,rms_theta_rel"
  echo "openfoam_twoPhaseEulerFoam,$(awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.3f", b - a }'),$foam_s,$(error_of "$tmp/foam/profiles.csv")"
  echo "gwflow_steady,$(awk -v a="$t1" -v b="$t2" 'BEGIN { printf "%.3f", b - a }'),$steady_s,$(error_of "$tmp/steady/profiles.csv")"
  echo "gwflow_transient_from_rest,$(awk -v a="$t2" -v b="$t3" 'BEGIN { printf "%.3f", b - a }'),$run_s,$(error_of "$tmp/run/profiles.csv")"
} > "$out/foam_benchmark.csv"
cat "$out/foam_benchmark.csv"
grep -h "steady at\|reached\|stopped" "$tmp/foam.log" "$tmp/run.log" || true
