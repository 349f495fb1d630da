#!/usr/bin/env bash
# gwflow run on the (x, z) model as a user runs it: a small wet box (the rigid Table 1 case, 8
# columns × 12 cells (4 ranks × the 2 columns a row reaches), from the steady flow with its inventory perturbed) on 1 rank and on 2 (and,
# labelled long, on 4 oversubscribed) under mpirun writes every output; the grains' and the fluid's volumes are conserved to round-off
# (relative 1e-13: a sum of ~1e2 terms of 1e-16 each); the runs agree to 1e-7 relative (the
# same method to Newton's tolerance, 1e-10: GMRES's preconditioner has a block per rank, the ranks
# change its iterates within that), and with MUMPS's LU instead of GMRES (domain.linear_solver =
# "direct") to 1e-7 as well; a killed run resumes; bad input is
# refused with status 2, the key named and no output. A box of 11 columns (not a multiple of 5:
# the colouring's runs of 6) runs on 2 ranks, and a closed box (domain.boundary_x = "walls") of
# 8 on 2 ranks: its volumes are kept, every column's discharge is 0 (the closed box's lid rows),
# and it reports no periodic wave theory. The same small box under the free surface
# (domain.top = "free_surface") on 1 and 2 ranks, and a small granular column's collapse.
set -eu
gwflow=$1; cases=$2; mpiexec=$3  # [four]: also on 4 ranks
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
small=(--cells 12 --until 0.05 --set domain.cells_x=8 --set transient.output_interval=0.025 --no-plot)
"$gwflow" run "$cases/plane2d/rigid_bed_box.toml" "${small[@]}" --out "$tmp/one"
"$mpiexec" --oversubscribe --allow-run-as-root -n 2 "$gwflow" run "$cases/plane2d/rigid_bed_box.toml" "${small[@]}" --out "$tmp/two"
"$gwflow" run "$cases/plane2d/rigid_bed_box.toml" "${small[@]}" --set 'domain.linear_solver="direct"' --out "$tmp/direct" > /dev/null
# 4 ranks oversubscribe 2 cores: 1.4 s alone, but ~50 s beside one other busy process (Open MPI's
# waiting ranks spin), as under ctest -j2; so only with the fourth argument `four` (the labelled
# test long.plane2d_ranks).
if [ "${4:-}" = four ]; then
  "$mpiexec" --oversubscribe --allow-run-as-root -n 4 "$gwflow" run "$cases/plane2d/rigid_bed_box.toml" "${small[@]}" --out "$tmp/four" > /dev/null
else
  cp -r "$tmp/two" "$tmp/four"
fi
"$mpiexec" --oversubscribe --allow-run-as-root -n 2 "$gwflow" run "$cases/plane2d/rigid_bed_box.toml" "${small[@]}" --set domain.cells_x=11 --out "$tmp/eleven" > /dev/null
"$mpiexec" --oversubscribe --allow-run-as-root -n 2 "$gwflow" run "$cases/plane2d/rigid_bed_box.toml" "${small[@]}" \
  --set 'domain.boundary_x="walls"' --set 'domain.initial="rest"' --out "$tmp/walls" > /dev/null
"$gwflow" run "$cases/plane2d/rigid_bed_free_surface.toml" "${small[@]}" --out "$tmp/free" > /dev/null
"$mpiexec" --oversubscribe --allow-run-as-root -n 2 "$gwflow" run "$cases/plane2d/rigid_bed_free_surface.toml" "${small[@]}" \
  --out "$tmp/free2" > /dev/null
# A granular column's collapse (domain.initial = "column"), small: 12 columns × 8 cells over 0.01 s.
"$gwflow" run "$cases/plane2d/collapse_loose.toml" --cells 8 --until 0.01 --set domain.cells_x=12 \
  --set transient.output_interval=0.005 --no-plot --out "$tmp/collapse" > /dev/null
"$mpiexec" --oversubscribe --allow-run-as-root -n 2 "$gwflow" run "$cases/plane2d/collapse_loose.toml" --cells 8 --until 0.01 \
  --set domain.cells_x=12 --set transient.output_interval=0.005 --no-plot --out "$tmp/collapse2" > /dev/null
"$gwflow" keys --check plane2d "$tmp/collapse/summary.json"
# The same collapse with Söderlind's H211PI step controller (domain.step_controller): the same
# outputs within the case's tolerance, and fewer steps rejected (measured 5 of 80 against 12 of 98).
"$gwflow" run "$cases/plane2d/collapse_loose.toml" --cells 8 --until 0.01 --set domain.cells_x=12 \
  --set transient.output_interval=0.005 --set domain.step_controller='"h211pi"' --no-plot --out "$tmp/collapse_pi" > /dev/null
for run in one two four direct eleven walls free free2; do
  for f in history.csv fields.h5 fields.xmf snapshot.csv summary.json; do
    [ -s "$tmp/$run/$f" ] || { echo "FAIL: $run has no $f"; exit 1; }
  done
  [ ! -e "$tmp/$run/summary.json" ] || "$gwflow" keys --check plane2d "$tmp/$run/summary.json" > /dev/null ||
    { "$gwflow" keys --check plane2d "$tmp/$run/summary.json"; exit 1; }
done
/usr/bin/python3 - "$tmp" <<'PY'
import csv, json, math, sys
tmp = sys.argv[1]
def history(run):
    return list(csv.DictReader(open(f"{tmp}/{run}/history.csv")))
one, two, four, direct = history("one"), history("two"), history("four"), history("direct")
assert len(one) == len(two) == len(four) == len(direct) == 3, (len(one), len(two), len(four), len(direct))
for name in ("solid_volume", "fluid_volume"):
    v = [float(r[name]) for r in one]
    assert max(abs(x - v[0]) for x in v) <= 1e-13 * v[0], (name, v)
worst = 0.0
for other in (two, four, direct):
    for a, b in zip(one, other):
        for k in a:
            x, y = float(a[k]), float(b[k])
            worst = max(worst, abs(x - y) / max(abs(x), 1e-30))
assert worst <= 1e-7, worst
s1, s2 = (json.load(open(f"{tmp}/{run}/summary.json")) for run in ("one", "two"))
assert s1["completed"] and s2["completed"] and s1["ranks"] == 1 and s2["ranks"] == 2
assert abs(s1["solid_volume_relative_change"]) <= 1e-13
xmf = open(f"{tmp}/one/fields.xmf").read()
assert xmf.count("<Time Value=") == 3 and "fields.h5:/alpha_s" in xmf and "fields.h5:/p_f_excess" in xmf
# The fluid's excess pressure: finite everywhere, and not uniform (the perturbed box's lid
# pressure varies along x to keep the discharges equal).
snap = list(csv.DictReader(open(f"{tmp}/one/snapshot.csv")))
p = [float(r["p_f_excess"]) for r in snap]
assert all(math.isfinite(v) for v in p) and max(p) > min(p), (min(p), max(p))
sw = json.load(open(f"{tmp}/walls/summary.json"))
assert sw["completed"] and sw["boundary_x"] == "walls" and "linear_theory" not in sw["perturbation_mode"], sw
assert abs(sw["solid_volume_relative_change"]) <= 1e-13 and abs(sw["fluid_volume_relative_change"]) <= 1e-13, sw
hw = list(csv.DictReader(open(f"{tmp}/walls/history.csv")))
# the grains may go down while the water goes up, but the mixture's net discharge is 0
assert all(abs(float(r["solid_discharge"]) + float(r["fluid_discharge"])) < 1e-9 for r in hw), \
    [(r["solid_discharge"], r["fluid_discharge"]) for r in hw]
# Under the free surface: the mixture's volume (the grid's and the layers' above h) is kept to
# round-off, the grains' to second order in the surface's amplitude (at 1 % of the inventory:
# below 1e-5 here); the surface moves; 1 and 2 ranks agree; linear theory's limit is the analysis
# under a free surface.
f1, f2 = history("free"), history("free2")
mix = [float(r["solid_volume"]) + float(r["fluid_volume"]) for r in f1]
assert max(abs(x - mix[0]) for x in mix) <= 1e-13 * mix[0], mix
sv = [float(r["solid_volume"]) for r in f1]
assert max(abs(x - sv[0]) for x in sv) <= 1e-5 * sv[0], sv
assert float(f1[-1]["surface_max"]) > 0 > float(f1[-1]["surface_min"]), f1[-1]
worst_free = max(abs(float(a[k]) - float(b[k])) / max(abs(float(a[k])), 1e-30) for a, b in zip(f1, f2) for k in a)
assert worst_free <= 1e-7, worst_free
sf = json.load(open(f"{tmp}/free/summary.json"))
lt = sf["perturbation_mode"]["linear_theory"]
assert sf["top"] == "free_surface" and lt["box_limit"] == lt["free_surface_full_model"], sf
# The collapse: both phases' volumes kept to round-off; at the start the column's inventory is
# α_c H_c = 0.55 × 0.048 m in the columns within 6 cm of the wall (2.5 cm each: the first two, and
# the third's centre at 6.25 cm is outside) and 0 beyond, so the front (where the inventory falls
# through 1 % of it) lies between the second and third centres; bed.csv has every output × column.
sc = json.load(open(f"{tmp}/collapse/summary.json"))
assert abs(sc["solid_volume_relative_change"]) <= 1e-13 and abs(sc["fluid_volume_relative_change"]) <= 1e-13, sc
f0 = sc["collapse"]["front_position_m"][0]
assert 0.0375 < f0 < 0.0625, f0
bed = list(csv.DictReader(open(f"{tmp}/collapse/bed.csv")))
assert len(bed) == 3 * 12, len(bed)
start = [float(r["inventory"]) for r in bed[:12]]
assert all(abs(v - 0.55 * 0.048) < 1e-12 for v in start[:2]) and all(v == 0.0 for v in start[2:]), start
# 1 and 2 ranks agree within the case's own tolerance, transient.tolerance = 1e-4, each quantity
# against its largest value over the run (the inventories against the largest inventory: an
# emptied column's, ~1e-9 m below 0 at round-off of the grains' fluxes, has no scale of its own).
# The ranks' Newton iterates differ within Newton's tolerance (GMRES's preconditioner has a block
# per rank), and in this violent start TS's step choices follow them.
c1, c2 = history("collapse"), history("collapse2")
def scale(k):
    keys = ("inventory_min", "inventory_max") if k.startswith("inventory") else (k,)
    return max(max(abs(float(r[q])) for r in c1) for q in keys) or 1e-30
worst_collapse = max(abs(float(a[k]) - float(b[k])) / scale(k) for a, b in zip(c1, c2) for k in a)
assert len(c1) == len(c2) == 3 and worst_collapse <= 1e-4, worst_collapse
cp = history("collapse_pi")
worst_pi = max(abs(float(a[k]) - float(b[k])) / scale(k) for a, b in zip(c1, cp) for k in a)
sp = json.load(open(f"{tmp}/collapse_pi/summary.json"))
assert len(cp) == 3 and worst_pi <= 1e-4 and sp["rejected_steps"] < sc["rejected_steps"], (worst_pi, sp["rejected_steps"], sc["rejected_steps"])
print(f"plane2d: the collapse's front starts at {100 * f0:.2f} cm; 1 and 2 ranks agree to {worst_collapse:.1e}; H211PI steps "
      f"to {worst_pi:.1e}, {sp['rejected_steps']} steps rejected against {sc['rejected_steps']}")
print(f"plane2d: the ranks' runs agree to {worst:.2e} ({worst_free:.2e} under a free surface); volumes kept to "
      f"{abs(s1['solid_volume_relative_change']):.1e}")
PY
# Restart and resume: a run killed (SIGKILL) once its second restart is written goes on with
# --resume to the end: every output time once in history.csv, the volumes kept, and the end state
# the uninterrupted run's to 1e-4 relative in the discharges and energies (BDF restarts at first
# order and takes other steps; its tolerance is the case's 1e-5).
( "$gwflow" run "$cases/plane2d/rigid_bed_box.toml" "${small[@]}" --out "$tmp/killed" > /dev/null 2>&1 & pid=$!
  for _ in $(seq 600); do [ -e "$tmp/killed/restart.h5" ] && break; sleep 0.02; done
  first=$(stat -c %s "$tmp/killed/restart.h5" 2>/dev/null || echo 0)  # t = 0's; wait for the next output's
  for _ in $(seq 600); do [ "$(stat -c %s "$tmp/killed/restart.h5" 2>/dev/null || echo 0)" != "$first" ] && break; sleep 0.02; done
  kill -9 $pid 2>/dev/null || true; wait $pid 2>/dev/null || true )
[ -e "$tmp/killed/restart.h5" ] || { echo "FAIL: no restart.h5 before the kill"; exit 1; }
# Resumed with the other linear solver: the method may change on a resume, the problem may not.
"$gwflow" run "$cases/plane2d/rigid_bed_box.toml" "${small[@]}" --set 'domain.linear_solver="direct"' --out "$tmp/killed" --resume > /dev/null
/usr/bin/python3 - "$tmp" <<'PY'
import csv, json, sys
tmp = sys.argv[1]
whole = list(csv.DictReader(open(f"{tmp}/one/history.csv")))
resumed = list(csv.DictReader(open(f"{tmp}/killed/history.csv")))
assert [r["time"] for r in resumed] == [r["time"] for r in whole], [r["time"] for r in resumed]
v = [float(r["solid_volume"]) for r in resumed]
assert max(abs(x - v[0]) for x in v) <= 1e-13 * v[0]
for k in ("solid_discharge", "fluid_discharge", "kinetic_energy", "fluctuation_energy"):
    a, b = float(whole[-1][k]), float(resumed[-1][k])
    assert abs(a - b) <= 1e-4 * abs(a), (k, a, b)
s = json.load(open(f"{tmp}/killed/summary.json"))
assert s["completed"] and s["resumed_from_s"] is not None
print(f"plane2d: killed and resumed from t = {s['resumed_from_s']} s to the end")
PY
fail=0
refused() {  # refused <expected text> <args...>: exit 2, the message, no output
  local want=$1; shift
  out=$("$@" --out "$tmp/out" 2>&1); rc=$?
  if [ $rc -ne 2 ]; then echo "FAIL (rc=$rc, want 2): $*"; fail=1; fi
  if ! grep -q -- "$want" <<<"$out"; then echo "FAIL (message lacks '$want'): $* -> $out"; fail=1; fi
  if [ -e "$tmp/out" ]; then echo "FAIL (wrote output): $*"; fail=1; rm -rf "$tmp/out"; fi
}
set +e
refused "domain.cells_x" "$gwflow" run "$cases/plane2d/rigid_bed_box.toml" --set domain.cells_x=2
refused "domain.cells_x" "$gwflow" run "$cases/plane2d/rigid_bed_box.toml" --set domain.cells_x=0
refused "domain.length" "$gwflow" run "$cases/plane2d/rigid_bed_box.toml" --set domain.length=-1
refused "domain.perturbation_wavelengths" "$gwflow" run "$cases/plane2d/rigid_bed_box.toml" --set domain.perturbation_wavelengths=13
refused "packing limit" "$gwflow" run "$cases/plane2d/rigid_bed_box.toml" --set domain.perturbation=0.5 --cells 12
refused "domain.length" "$gwflow" run "$cases/rigid_bed.toml" --set domain.length=1
refused "plane shear" "$gwflow" run "$cases/plane_shear.toml" --set domain.model='"plane2d"' --set domain.length=1 --set domain.cells_x=5
refused "transient.changes" "$gwflow" run "$cases/rigid_bed_transient.toml" --set domain.model='"plane2d"' --set domain.length=1 --set domain.cells_x=5
refused "no restart file" "$gwflow" run "$cases/plane2d/rigid_bed_box.toml" "${small[@]}" --resume
cp -r "$tmp/one" "$tmp/other"
out=$("$gwflow" run "$cases/plane2d/rigid_bed_box.toml" --cells 12 --set domain.cells_x=8 --set transient.output_interval=0.025 --no-plot --set grains.density=2000 --until 0.075 --resume --out "$tmp/other" 2>&1); rc=$?
{ [ $rc -eq 2 ] && grep -q "grains.density" <<<"$out"; } || { echo "FAIL (rc=$rc): a restart of other parameters resumed: $out"; fail=1; }
refused "ranks" "$mpiexec" --oversubscribe --allow-run-as-root -n 4 "$gwflow" run "$cases/plane2d/rigid_bed_box.toml" --set domain.cells_x=7 --cells 12
refused "domain.downslope_scheme" "$gwflow" run "$cases/plane2d/rigid_bed_box.toml" --set domain.cells_x=4
refused "domain.downslope_scheme" "$gwflow" run "$cases/plane2d/rigid_bed_box.toml" --set domain.downslope_scheme='"muscl"'
refused "domain.linear_solver" "$gwflow" run "$cases/plane2d/rigid_bed_box.toml" --set domain.linear_solver='"lu"'
refused "domain.linear_solver" "$gwflow" run "$cases/rigid_bed.toml" --set domain.linear_solver='"direct"'
refused "domain.step_controller" "$gwflow" run "$cases/plane2d/rigid_bed_box.toml" --set domain.step_controller='"pid"'
refused "nowhere to go" "$gwflow" run "$cases/plane2d/rigid_bed_box.toml" --set domain.boundary_x='"walls"'
refused "domain.boundary_x" "$gwflow" run "$cases/plane2d/rigid_bed_box.toml" --set domain.boundary_x='"open"'
refused "domain.top" "$gwflow" run "$cases/plane2d/rigid_bed_box.toml" --set domain.top='"open"'
refused "domain.top" "$gwflow" run "$cases/plane2d/closed_flume.toml" --set domain.top='"free_surface"'
refused "domain.top" "$gwflow" run "$cases/plane2d/rigid_bed_free_surface.toml" --set scene.fluid='"none"'
refused "domain.top" "$gwflow" run "$cases/rigid_bed.toml" --set domain.top='"free_surface"'
refused "walls" "$gwflow" run "$cases/plane2d/collapse_dense.toml" --set domain.boundary_x='"periodic"'
refused "must fit" "$gwflow" run "$cases/plane2d/collapse_dense.toml" --set domain.column_height=0.09
refused "packing limit" "$gwflow" run "$cases/plane2d/collapse_dense.toml" --set domain.column_solid_fraction=0.7
refused "too coarse for the granular column" "$gwflow" run "$cases/plane2d/collapse_dense.toml" --set domain.cells_x=8
refused "domain.column_length" "$gwflow" run "$cases/plane2d/collapse_dense.toml" --set domain.initial='"rest"'
exit $fail
