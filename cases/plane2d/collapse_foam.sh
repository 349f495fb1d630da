#!/usr/bin/env bash
# The dense column's collapse (collapse_dense.toml) by gwflow and by twoPhaseEulerFoam on the same
# closures (closures.preset = "openfoam": OpenFOAM's kinetic theory, JohnsonJackson friction,
# GidaspowErgunWenYu drag) and the same 30 × 16 cells: gwflow run against gwflow foam (the box's
# twin, docs/plane2d.md "OpenFOAM's twin of the collapse"), their fronts and bed pore pressures
# side by side (OUT/collapse_foam.md, OUT/collapse_foam.png). With --study, also both codes on
# coarser grids and OpenFOAM on finer ones over the first 0.2 s, each against the finest (OpenFOAM's
# step halved with its cells: 4e-4 … 5e-5 s). About 2 minutes; 8 more with --study (2 cores).
#   cases/plane2d/collapse_foam.sh [OUT] [--study]     (default out/collapse_foam)
set -eu
here=$(cd "$(dirname "$0")" && pwd)
g=$here/../../build/app/gwflow
out=${1:-out/collapse_foam}
study=${2:-}
case=$here/collapse_dense.toml
preset=(--set closures.preset=openfoam)
mkdir -p "$out"
"$g" run "$case" "${preset[@]}" --no-plot --out "$out/gwflow" > "$out/gwflow.log" 2>&1 &
"$g" foam "$case" "${preset[@]}" --out "$out/foam" > "$out/foam.log" 2>&1
wait $! || { tail -3 "$out/gwflow.log"; exit 1; }
if [ "$study" = --study ]; then
  for spec in "15 8 4e-4" "30 16 2e-4" "60 32 1e-4" "120 64 5e-5"; do
    read -r nx nz dt <<<"$spec"
    grid=(--set domain.cells_x="$nx" --set numerics.cells="$nz" --until 0.2)
    "$g" foam "$case" "${preset[@]}" "${grid[@]}" --time-step "$dt" --out "$out/study/foam_$nx" > "$out/study_foam_$nx.log" 2>&1
    # gwflow's 60 × 32 box takes hours with this preset's start (its steps of 1e-5 s and less):
    # the coarser two only.
    [ "$nx" -le 30 ] && "$g" run "$case" "${preset[@]}" "${grid[@]}" --no-plot --out "$out/study/gwflow_$nx" > "$out/study_gwflow_$nx.log" 2>&1
  done
fi
/usr/bin/python3 "$here/../../tools/collapse_twins.py" "$out"
