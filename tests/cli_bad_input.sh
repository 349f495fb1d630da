#!/usr/bin/env bash
# Each class of bad input: exit status 2, a message naming the key, no output folder.
set -u
gwflow=$1; cases=$2
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fail=0
check() {  # check <expected text> <args...>
  local want=$1; shift
  out=$("$gwflow" solve "$@" --out "$tmp/out" 2>&1); rc=$?
  if [ $rc -ne 2 ]; then echo "FAIL (rc=$rc, want 2): $*"; fail=1; fi
  if ! grep -q -- "$want" <<<"$out"; then echo "FAIL (message lacks '$want'): $* -> $out"; fail=1; fi
  if [ -e "$tmp/out" ]; then echo "FAIL (wrote output): $*"; fail=1; rm -rf "$tmp/out"; fi
}
check "scene.slop_deg" "$cases/erodible_bed.toml" --set scene.slop_deg=8
check "scene.depth" "$cases/erodible_bed.toml" --set scene.depth=0
check "grains.density" "$cases/erodible_bed.toml" --set grains.density=-1
check "mean_solid_fraction" "$cases/erodible_bed.toml" --set scene.mean_solid_fraction=0.8
check "alpha_min" "$cases/erodible_bed.toml" --set friction.alpha_min=0.71
check "slope_deg" "$cases/erodible_bed.toml" --set scene.slope_deg=95
check "restitution" "$cases/rigid_bed.toml" --set wall.restitution=2
check "must be a number" "$cases/erodible_bed.toml" --set 'scene.depth="deep"'
check "numerics.cells" "$cases/erodible_bed.toml" --cells -5
check "cannot open" "$tmp/missing.toml"
printf '[scene]\nbed = "erodible"\n' > "$tmp/short.toml"
check "missing key" "$tmp/short.toml"
printf 'this is = = not toml\n' > "$tmp/bad.toml"
check "not valid TOML" "$tmp/bad.toml"
[ $fail -eq 0 ] && echo "all bad inputs refused with status 2"
exit $fail
