#!/usr/bin/env bash
# Each class of bad input: exit status 2, a message naming the key, no output folder.
set -u
gwflow=$1; cases=$2
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fail=0
refused() {  # refused <subcommand> <expected text> <args...>: exit 2, the message, no output
  local cmd=$1 want=$2; shift 2
  out=$("$gwflow" "$cmd" "$@" --out "$tmp/out" 2>&1); rc=$?
  if [ $rc -ne 2 ]; then echo "FAIL (rc=$rc, want 2): $cmd $*"; fail=1; fi
  if ! grep -q -- "$want" <<<"$out"; then echo "FAIL (message lacks '$want'): $cmd $* -> $out"; fail=1; fi
  if [ -e "$tmp/out" ]; then echo "FAIL (wrote output): $cmd $*"; fail=1; rm -rf "$tmp/out"; fi
}
check() { refused solve "$@"; }
check "scene.slop_deg" "$cases/erodible_bed.toml" --set scene.slop_deg=8
check "scene.depth" "$cases/erodible_bed.toml" --set scene.depth=0
check "grains.density" "$cases/erodible_bed.toml" --set grains.density=-1
check "mean_solid_fraction" "$cases/erodible_bed.toml" --set scene.mean_solid_fraction=0.8
check "alpha_min" "$cases/erodible_bed.toml" --set friction.alpha_min=0.71
check "slope_deg" "$cases/erodible_bed.toml" --set scene.slope_deg=95
check "gwflow run" "$cases/rigid_bed.toml" --set scene.slope_deg=0  # a level chute: nothing to solve for
# … nor to analyse: stability said so after its whole cold path failed (a 2-kB message, exit 1).
refused stability "gwflow run" "$cases/rigid_bed.toml" --set scene.slope_deg=0 --no-plot
check "restitution" "$cases/rigid_bed.toml" --set wall.restitution=2
check "must be a number" "$cases/erodible_bed.toml" --set 'scene.depth="deep"'
check "numerics.cells" "$cases/erodible_bed.toml" --cells -5
check "cannot open" "$tmp/missing.toml"
check "is a folder, not a case file" "$cases"
printf '[scene]\nbed = "erodible"\n' > "$tmp/short.toml"
check "missing key" "$tmp/short.toml"
printf 'this is = = not toml\n' > "$tmp/bad.toml"
check "not valid TOML" "$tmp/bad.toml"
check "closures.random_close_packing" "$cases/rigid_bed.toml" --set closures.radial_distribution=torquato --set closures.random_close_packing=0.5
check "grains.contact_friction" "$cases/rigid_bed.toml" --set closures.frictional_restitution=chialvo_sundaresan

# gwflow shear: the points and the range.
refused shear "no column 'shear_rate'" "$cases/rigid_bed.toml" --points <(printf 'solid_fraction\n0.3\n')
printf 'solid_fraction,shear_rate,grains.restitution_dry\n0.3,20,0.9\n0.4,x,0.9\n' > "$tmp/points.csv"
refused shear "line 3, column 'shear_rate'" "$cases/rigid_bed.toml" --points "$tmp/points.csv"
printf 'solid_fraction,shear_rate,grains.restitution_dry\n0.3,20,1.5\n' > "$tmp/points.csv"
refused shear "grains.restitution_dry" "$cases/rigid_bed.toml" --points "$tmp/points.csv"
refused shear "--alpha" "$cases/rigid_bed.toml" --alpha 0.6:0.2:5
refused shear "--rate" "$cases/rigid_bed.toml" --rate 0

# gwflow calibrate: a fit's bounds and scale.
printf 'z,alpha_s,u_s,theta\n0.01,0.5,0.1,1e-4\n0.02,0.5,0.2,1e-4\n' > "$tmp/data.csv"
check_cal() { local want=$1; shift; refused calibrate "$want" "$cases/erodible_bed.toml" "$tmp/data.csv" --sigma alpha_s=0.01 \
  --sigma u_s=0.01 --sigma theta=1e-5 "$@"; }
check_cal "can only be 'log'" --fit grains.restitution_dry=0.3:0.95:linear
check_cal "lower bound > 0" --fit grains.sidewall_friction=0:1:log
check_cal "within its bounds" --fit grains.restitution_dry=0.3:0.5
check_cal "outside its bounds" --fit grains.restitution_dry=0.3:0.95 --start grains.restitution_dry=0.2,0.5
check_cal "which is not fitted" --fit grains.restitution_dry=0.3:0.95 --start grains.friction_angle_deg=20

# gwflow cg: bad inputs are refused the same way.
check_cg() { local want=$1; shift; refused cg "$want" "$@" --no-plot; }
check_cg "no particle dump matches" --particles "$tmp/none.*"
check_cg "no run manifest" "$tmp"
check_cg "give a run folder" --kernel gauss
printf 'ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n1\nITEM: BOX BOUNDS pp pp ff\n0 1\n0 1\n0 1\nITEM: ATOMS id x y z\n1 0.5 0.5 0.5\n' > "$tmp/d.txt"
check_cg "no 'vx' column" --particles "$tmp/d.txt"
check_cg "kernel" --particles "$tmp/d.txt" --kernel triangle
check_cg "needs the time step" --particles "$tmp/d.txt" --t0 1.0
check_cg "contact frame has 4 columns" --particles "$tmp/d.txt" --contacts "$tmp/d.txt"
printf "x" > "$tmp/p.bin"
check_cg "carries no column names" --particles "$tmp/p.bin"
echo '{"dumps": {}}' > "$tmp/run.json"
check_cg "has no 'particles'" "$tmp"

# gwflow dem: a bad DEM case is refused before LIGGGHTS starts.
check_dem() { local want=$1; shift; refused dem "$want" "$@" --no-plot; }
dem_case="$(dirname "$cases")/cases/dem/small_chute.toml"
check_dem "valid keys in \[grains\]" "$dem_case" --set grains.cont=5
check_dem "prime" "$dem_case" --set run.seed=20000
check_dem "contact time" "$dem_case" --set run.timestep=1e-3
check_dem "cannot open" "$tmp/missing.toml"
check_dem "--np must be" "$dem_case" --np 0
# gwflow run / stability: the case is checked, and every parameter change, before time stepping.
refused run "transient.changes" "$cases/rigid_bed_transient.toml" --set 'transient.changes="6 scene.slope_deg=24"' --no-plot
refused run "slope_deg" "$cases/rigid_bed_transient.toml" --set 'transient.changes="6: scene.slope_deg=95"' --no-plot
refused run "valid keys in \[transient\]" "$cases/rigid_bed_transient.toml" --set transient.untill=3 --no-plot
refused run "must be a finite time > 0 s" "$cases/rigid_bed_transient.toml" --until -1 --no-plot
refused run "must be a finite time > 0 s" "$cases/rigid_bed_transient.toml" --until nan --no-plot
refused run "must be a finite time > 0 s" "$cases/rigid_bed_transient.toml" --until inf --no-plot
refused run "numerics.cells" "$cases/rigid_bed_transient.toml" --cells 0 --no-plot
refused stability "--modes" "$cases/erodible_bed.toml" --modes -1 --no-plot
refused stability "--top" "$cases/erodible_bed.toml" --top roof --no-plot
# Sentinels are not values: --cells 0 is refused as numerics.cells is, not taken for the case's
# own; --samples 0 or −3 is refused, not taken for the spec's.
check "numerics.cells" "$cases/erodible_bed.toml" --cells 0
refused sweep "--samples" "$cases/sweeps/stress.toml" --samples 0
refused sweep "--samples" "$cases/sweeps/stress.toml" --samples -3
refused stability "scene.slop_deg" "$cases/erodible_bed.toml" --set scene.slop_deg=8 --no-plot
# gwflow compare reads every value or says which it cannot (file, line, column); a field asked for
# by --fields must be in both files; what it leaves out it says (a file cut short: the depths
# outside its range).
"$gwflow" solve "$cases/rigid_bed.toml" --cells 60 --no-plot --out "$tmp/ref" > /dev/null
ref="$tmp/ref/profiles.csv"
awk -F, 'NR == 5 {$2 = "nan"} {print}' OFS=, "$ref" > "$tmp/nan.csv"
awk -F, 'NR == 6 {$3 = "inf"} {print}' OFS=, "$ref" > "$tmp/inf.csv"
awk -F, 'NR == 7 {$3 = "abc"} {print}' OFS=, "$ref" > "$tmp/text.csv"
cut -d, -f1-4,6 "$ref" > "$tmp/notheta.csv"
refused compare "nan.csv:5: column 'alpha_s': 'nan' is not a finite number" "$tmp/nan.csv" "$ref" --no-plot
refused compare "inf.csv:6: column 'u_s': 'inf' is not a finite number" "$tmp/inf.csv" "$ref" --no-plot
refused compare "text.csv:7: column 'u_s': 'abc' is not a finite number" "$tmp/text.csv" "$ref" --no-plot
refused compare "has no column 'theta'" "$tmp/notheta.csv" "$ref" --fields alpha_s,theta --no-plot
head -20 "$ref" > "$tmp/cut.csv"
out=$("$gwflow" compare "$tmp/cut.csv" "$ref" --out "$tmp/cmp" --no-plot 2>&1)
grep -q "41 of B's 60 depths lie outside A's z range" <<<"$out" || { echo "FAIL (a file cut short compared without a word): $out"; fail=1; }
rm -rf "$tmp/cmp"
# The reference cut short (A whole): A's depths beyond it are said, too.
out=$("$gwflow" compare "$ref" "$tmp/cut.csv" --out "$tmp/cmp" --no-plot 2>&1)
grep -q "41 of A's 60 depths lie beyond B's z range" <<<"$out" || { echo "FAIL (a reference cut short compared without a word): $out"; fail=1; }
rm -rf "$tmp/cmp"
# A file cut inside a row (no end of line): its last number may have lost digits and still parse.
head -c 1000 "$ref" > "$tmp/cutrow.csv"
refused compare "cutrow.csv:.*: the last row has no end of line" "$tmp/cutrow.csv" "$ref" --no-plot

# Plane shear: a chute's keys refused by name, and the paths that do not take it.
check "scene.slope_deg" "$cases/plane_shear.toml" --set scene.slope_deg=5
check "shear.wall_speed" "$cases/rigid_bed.toml" --set shear.wall_speed=1
check "shear.normal_stress" "$cases/plane_shear.toml" --set shear.control=pressure
sed -e '/^mean_solid_fraction/d' -e 's/^control = .*/control = "pressure"\nnormal_stress = 25.0/' "$cases/plane_shear.toml" > "$tmp/pressure.toml"
refused run "fixed gap" "$tmp/pressure.toml" --no-plot
refused stability "plane_shear" "$cases/plane_shear.toml" --no-plot
refused foam "plane_shear" "$cases/plane_shear.toml"
[ $fail -eq 0 ] && echo "all bad inputs refused with status 2"
exit $fail
