#!/usr/bin/env bash
# The stress sweep's first SAMPLES cases (default 100; cases/sweeps/stress.toml) with each closure
# set of docs/model.md ("Closure alternatives"), steady only: every case's outcome (steady, static,
# accelerating, jammed, failed, invalid), NaN or crash, and the share of the flows that are not
# static or accelerating that converge. The cold path's column from rest gets 160,000 IDA steps and
# the front-following start is off, as the regression sweep runs them (tests/cli_sweep.sh). The
# diverging radial distributions take α_c = 0.66, above the sample's largest α0 (0.65); the
# dilatancy's K = 1 and α_c = 0.6 are where the ranking's fit starts (cases/pipeline/rank_closures.sh).
# Writes OUT/<set>/sweep.csv and OUT/closure_sets.md. CLOSURE_SETS="a b" runs only those sets (the
# others' sweep.csv in OUT, where there are any, are kept for the table).
#   cases/sweeps/closure_sets.sh [OUT] [SAMPLES]     (default out/closure_sets, 100; about 6 min a set on 2 cores)
set -eu
here=$(cd "$(dirname "$0")" && pwd)
g=$here/../../build/app/gwflow
out=${1:-out/closure_sets}
samples=${2:-100}
mkdir -p "$out"
run=("$g" sweep)
command -v mpirun > /dev/null && run=(mpirun --allow-run-as-root --oversubscribe -np 2 "$g" sweep)
sets=(
  "paper|"
  "torquato|closures.radial_distribution=torquato closures.random_close_packing=0.66"
  "chialvo_sundaresan_radial|closures.radial_distribution=chialvo_sundaresan closures.random_close_packing=0.66"
  "jenkins_extended|closures.dissipation=jenkins_extended closures.correlation_constant=2"
  "frictional_restitution|closures.frictional_restitution=chialvo_sundaresan grains.contact_friction=0.5"
  "johnson_jackson_schaeffer|closures.frictional_stress=johnson_jackson_schaeffer"
  "mu_i|closures.frictional_stress=mu_i"
  "mu_i_dilatancy|closures.frictional_stress=mu_i closures.dilatancy=pailha_pouliquen friction.dilatancy_coefficient=1 friction.dilatancy_packing=0.6"
  "legendre_restitution|closures.restitution=legendre"
)
names=()
for entry in "${sets[@]}"; do
  IFS='|' read -r name keys <<<"$entry"
  names+=("$name")
  if [ -n "${CLOSURE_SETS:-}" ] && [[ " $CLOSURE_SETS " != *" $name "* ]]; then continue; fi
  args=(); for kv in $keys; do args+=(--set "$kv"); done
  start=$(date +%s)
  "${run[@]}" "$here/stress.toml" --samples "$samples" --transient-samples 0 --column-steps 160000 --front-following-legs 0 \
    "${args[@]}" --out "$out/$name" > "$out/$name.log" 2>&1 || echo "$name: the sweep exited with $?"
  echo $(( $(date +%s) - start )) > "$out/$name.seconds"
  echo "$name: $(tail -1 "$out/$name.log")"
done
/usr/bin/python3 - "$out" "${names[@]}" <<'PY'
import csv, math, sys
out, names = sys.argv[1], sys.argv[2:]
lines = ["| closure set | cases | steady | static | accelerating | jammed | failed | invalid | NaN in a state | converged (of the flows) | wall time |",
         "|---|---|---|---|---|---|---|---|---|---|---|"]
for n in names:
    try:
        rows = list(csv.DictReader(open(f"{out}/{n}/sweep.csv")))
    except FileNotFoundError:
        lines.append(f"| {n} | no sweep.csv | | | | | | | | | |")
        continue
    count = lambda o: sum(r["outcome"] == o for r in rows)
    nan = sum(r["outcome"] in ("steady", "static") and any(r[k] in ("nan", "-nan") for k in ("alpha_min", "alpha_max", "theta_min", "surface_velocity"))
              for r in rows)
    flows = len(rows) - count("static") - count("accelerating")
    seconds = open(f"{out}/{n}.seconds").read().strip()
    lines.append(f"| {n} | {len(rows)} | {count('steady')} | {count('static')} | {count('accelerating')} | {count('jammed_on_path')} | "
                 f"{count('failed')} | {count('invalid')} | {nan} | {count('steady')}/{flows} = {100 * count('steady') / max(flows, 1):.1f} % | {seconds} s |")
open(f"{out}/closure_sets.md", "w").write("\n".join(lines) + "\n")
print("\n".join(lines))
PY
