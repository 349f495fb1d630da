#!/usr/bin/env bash
# DEM throughput: particle-steps per second of the small chute, plain (dry) and coupled to the
# fluid (saturated), at 1 and 2 MPI ranks, over the same fixed 0.6 s of simulated time each, and
# the coupling's share of the wall time. Writes docs/data/dem_throughput.csv.
# usage: bench/dem_throughput.sh [build/app/gwflow] [cases] [docs/data/dem_throughput.csv]
set -eu
gwflow=${1:-build/app/gwflow}; cases=${2:-cases}; csv=${3:-docs/data/dem_throughput.csv}
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fixed="--set run.max_spinup=0.5 --set run.steady_window=10 --set run.sample_time=0.1 --set run.contacts=false --no-plot"
echo "case,ranks,particle_steps_per_second,wall_time_s,coupling_fraction" > "$csv"
for np in 1 2; do
  for c in small_chute saturated_chute; do
    "$gwflow" dem "$cases/dem/$c.toml" --np $np --out "$tmp/$c.$np" $fixed > /dev/null
    /usr/bin/python3 - "$tmp/$c.$np/run.json" "$c" "$np" >> "$csv" <<'PY'
import json, sys
m = json.load(open(sys.argv[1]))
share = m.get("fluid", {}).get("coupling_fraction_of_wall_time", 0.0)
print(f"{sys.argv[2]},{sys.argv[3]},{m['particle_steps_per_second']:.4e},{m['wall_time_s']:.2f},{share:.4f}")
PY
  done
done
cat "$csv"
