#!/usr/bin/env bash
# The basin check of every region-of-attraction example (docs/roa.md): `tfgen
# roa` certifies {V < gamma}, then `tfsim state --basin --roa` samples the box
# and no sample inside the certified set may fail to converge (tfsim exit 0,
# summary.json: inside > 0 and inside_converged == inside for every basin).
# Van der Pol (default V, --degree 4, --degree 6), x1x2 (default and
# --V "x1^2 + x2^2" --d 2), three_state, x1x2_box (every p of its grid), and
# the pendulum's LMI controller on its polynomial model. Args: tfgen, tfsim,
# the source tree.
set -u
tfgen=$1; tfsim=$2; src=$3; ex=$src/examples/roa
py=/usr/bin/python3
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
export TFGEN_CACHE_DIR=$tmp/cache
fails=0
ok() { echo "ok: $*"; }
bad() { echo "FAIL: $*"; fails=$((fails+1)); }

# check TAG PROBLEM "TFGEN ARGS" "TFSIM ARGS": certify, then sample the basin against the certificate
check() {
  local tag=$1 problem=$2 name; name=$(basename "$problem" .json)
  local out=$tmp/$tag
  # shellcheck disable=SC2086
  if ! eval "\"$tfgen\" roa \"$problem\" $3 --out \"$out/c\"" >"$tmp/$tag.roa.txt" 2>&1; then
    bad "$tag: tfgen roa: $(tail -2 "$tmp/$tag.roa.txt")"; return
  fi
  # shellcheck disable=SC2086
  if ! eval "\"$tfsim\" state \"$problem\" $4 --roa \"$out/c/$name.roa.json\" --out \"$out/s\" --quiet" >"$tmp/$tag.sim.txt" 2>&1; then
    bad "$tag: tfsim state exit $?: $(tail -3 "$tmp/$tag.sim.txt")"; return
  fi
  local counts
  if counts=$($py - "$out/s/summary.json" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))["roa"]
bs = r["basins"]
good = r["held"] and bs and all(b["inside"] > 0 and b["inside_converged"] == b["inside"] and b["inside_not_converged"] == 0 for b in bs)
print(", ".join(f"{b['inside_converged']}/{b['inside']} inside converged, coverage {b['coverage']:.3f}" for b in bs))
sys.exit(0 if good else 1)
PY
  ); then ok "$tag: $(grep -m1 '^certified' "$tmp/$tag.roa.txt" | cut -c1-60): $counts"
  else bad "$tag: a sample inside the certified set did not converge (or none inside): $counts"; fi
}

B2="--basin x1=-3:3,x2=-3:3 --samples 600 --bound 100"
check vdp        "$ex/vdp.json"  ""             "$B2 --t-end 25"
check vdp4       "$ex/vdp.json"  "--degree 4"   "$B2 --t-end 25"
check vdp6       "$ex/vdp.json"  "--degree 6"   "$B2 --t-end 25"
check x1x2       "$ex/x1x2.json" ""             "$B2 --t-end 20"
check x1x2_V     "$ex/x1x2.json" "--V 'x1^2 + x2^2' --d 2" "$B2 --t-end 20"
check three      "$ex/three_state.json" ""      "--basin x1=-3:3,x2=-3:3,x3=-3:3 --samples 600 --bound 100 --t-end 40"
check box        "$ex/x1x2_box.json" ""         "$B2 --t-end 20"

# the pendulum: the LMI controller of examples/convex/pendulum.json on its polynomial model
if "$tfgen" lmi "$src/examples/convex/pendulum.json" --decay 1 --out "$tmp/lmi" >"$tmp/lmi.txt" 2>&1; then
  check pendulum "$src/examples/convex/pendulum_poly.json" "--controller '$tmp/lmi/pendulum.hpp'" \
    "--controller '$tmp/lmi/pendulum.hpp' --basin x1=-0.05:0.05,x2=-0.05:0.05,x3=-0.05:0.05,x4=-0.05:0.05 --samples 400 --bound 100 --t-end 20"
else bad "tfgen lmi pendulum: $(tail -2 "$tmp/lmi.txt")"; fi

[ $fails -eq 0 ] && echo "all roa basin checks passed" || { echo "$fails failures"; exit 1; }
