#!/usr/bin/env bash
# The front-following start's nudge (Newton at m ± 0.001, ± 0.01 after a leg that takes no step) on
# the stress sweep's case 606 (exact inputs; 158 mm of 0.56 mm grains of 1,863 kg/m³ in water on an
# erodible bed at 16.4°), with the other last starts off so that it runs at once. Without the nudge
# its path stops at a leg with no step at μf = 0.0198 Pa s;
# with it the path goes on past that fold to lower viscosities (measured: it stalls at 0.0133 Pa s
# after 2 nudges, 132 regrids). The solve still fails, and must say where its path ended, below
# 0.0198 Pa s. About 11 min on one core.
set -eu
gwflow=$1; cases=$2
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
cmd=$("$gwflow" sweep "$cases/sweeps/stress.toml" --only 606 --print-cases)
rc=0
"$gwflow" ${cmd#gwflow } --set numerics.transient_start=false --set numerics.depth_start=false \
  --set numerics.coarse_start=false --out "$tmp/o" --no-plot > "$tmp/log" 2>&1 || rc=$?
/usr/bin/python3 - "$tmp/o" "$rc" <<'PY'
import json, re, sys
s = json.load(open(f"{sys.argv[1]}/summary.json"))
message = s["message"]
front = message[message.index("the front-following start:"):]
mu = float(re.search(r"at μf = ([0-9.e+-]+) Pa s", front).group(1))
if s["converged"]:
    print(f"case 606 converged ({message[-200:]}): update this test and docs/data/sweep.csv")
    sys.exit(0)
assert sys.argv[2] != "0", "a failed solve must exit non-zero"
assert mu < 0.0198, front
print(f"case 606: the front-following path ends at μf = {mu} Pa s ({front})")
PY
