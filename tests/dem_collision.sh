#!/usr/bin/env bash
# The squeeze film in a collision, as a user runs it (gwflow dem on cases/dem/collision/):
#  1. hard grains (E = 5 GPa, contacts too short for the film to act during them): the DEM's wet
#     restitution follows rigid-sphere lubrication theory with the same h_c and h_r, computed
#     independently in closed form (collision.hpp), never above it, and rebounds exactly where the
#     theory does. The band below it, 0.08 in e_wet/e_d, is what the closed form leaves out: the
#     film keeps damping, at its strength at h_r, through the contact itself, and that loss weighs
#     most near the rebound threshold (0.072 there for the wall, 0.065 between grains). Far from
#     it the DEM sits 0.003 (grains) and 0.013 (wall) below the theory; the wall's 0.013 at
#     St = 2000, where the film is negligible, is not explained yet;
#  2. the experiments' facts (Joseph et al. 2001; Gondret et al. 2002): no rebound at St ≤ 5,
#     e_wet rising with St, and e_wet/e_d above 0.95 at St = 2000.
set -eu
gwflow=$1; cases=$2
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
for target in wall sphere; do
  "$gwflow" dem "$cases/dem/collision/sphere_$target.toml" --set contact.youngs_modulus=5e9 --set collision.points=9 \
    --out "$tmp/$target" --no-plot > "$tmp/$target.log" 2>&1 || { cat "$tmp/$target.log"; exit 1; }
  /usr/bin/python3 - "$tmp/$target/collisions.csv" "$target" <<'PY'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
assert len(rows) == 9, len(rows)
prev = -1.0
for r in rows:
    st, e, theory = float(r["stokes"]), float(r["ratio"]), float(r["theory_ratio"])
    print(f"{sys.argv[2]}: St {st:8.3g}  e_wet/e_d {e:.4f}  theory {theory:.4f}  experiments' fit {float(r['experimental_ratio']):.4f}")
    assert (e > 0) == (theory > 0), (st, e, theory)
    assert theory - 0.08 <= e <= theory + 1e-3, (st, e, theory)
    if st <= 5:
        assert e == 0, (st, e)
    assert e >= prev - 1e-3, (st, e, prev)
    prev = e
assert float(rows[-1]["ratio"]) > 0.95, rows[-1]
PY
done
