#!/usr/bin/env bash
# gwflow sweep on a small Latin-hypercube sample: it finishes, writes one row per case, and no
# case ends in a crash, a NaN in a converged state, or a converged state that breaks an invariant
# (0 ≤ αs < α_max, Θ > 0, budgets closed) — those would be `invalid`.
set -eu
gwflow=$1; cases=$2
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
"$gwflow" sweep "$cases/sweeps/stress.toml" --samples 24 --out "$tmp"
test "$(($(wc -l < "$tmp/sweep.csv") - 1))" -eq 24
awk -F, 'NR>1 { if ($12 == "invalid") bad++; if ($12 == "steady" && $20 != 1) bad++; if ($12 == "steady") ok++ }
         END { if (bad > 0 || ok < 3) { print "invalid rows:", bad, "steady:", ok; exit 1 } }' "$tmp/sweep.csv"
# A bad spec is refused with status 2.
printf '[sweep]\nsamples = 10\nbogus = 1\n' > "$tmp/bad.toml"
set +e; "$gwflow" sweep "$tmp/bad.toml" --out "$tmp/x" 2>/dev/null; rc=$?; set -e
test $rc -eq 2
echo "sweep ok"
