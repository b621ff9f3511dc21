#!/usr/bin/env bash
# Sharded sweeps (issue 16 part 2, docs/scale-out.md): each of the three
# sweeps (tfsim --report sensitivity, tfsim building --monte-carlo, tfsim
# state --basin) run unsharded and as 4 shards through GNU parallel, then
# `tfsim merge`d into the same --out: every report file is the same bytes
# (report.json, report.md, CSVs, figure scripts and PNGs); merging with a
# missing, a duplicated or a foreign shard (the line names the setting that
# differs), shards of another N, or an edited shard file (the line names the
# file and the key) fails with exit 2 and one line and writes nothing; a
# shard with its options in another order or its paths spelled otherwise
# (./, relative or absolute) is of the same sweep; bad --shard values, and
# --shard without its sweep, exit 2 with one line.
set -u
tfgen=$1; tfsim=$2; src=$3
py=/usr/bin/python3
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
export TFGEN_CACHE_DIR=${TFGEN_CACHE_DIR:-$tmp/cache}  # the suite's shared cache under CTest
ex=$src/examples/convex
fails=0
ok() { echo "ok: $*"; }
bad() { echo "FAIL: $*"; fails=$((fails+1)); }
command -v parallel >/dev/null || { echo "FAIL: GNU parallel is not installed (scripts/setup.sh --tests)"; exit 1; }

# same REF OUT: the two trees hold the same files with the same bytes, but
# timing.json and the process keys of the sensitivity runs' summary.json
# (tests/same_tree.py).
same() { $py "$src/tests/same_tree.py" "$1" "$2"; }

# sweep NAME SHARD_ARGS... -- UNSHARDED COMMAND...: runs the command into
# $tmp/NAME/out (then moved to ref), as shards 1..4 through GNU parallel
# into $tmp/NAME/s1..s4, merges them into $tmp/NAME/out and compares.
sweep() {
  local name=$1; shift
  local d=$tmp/$name; mkdir -p "$d"
  "$@" --out "$d/out" --quiet >"$d/log" 2>&1 || { bad "$name: unsharded run failed: $(tail -2 "$d/log")"; return; }
  mv "$d/out" "$d/ref"
  local t0; t0=$(date +%s%N)
  parallel --will-cite --halt now,fail=1 "$@" --shard {}/4 --out "$d/s{}" --quiet ::: 1 2 3 4 >"$d/plog" 2>&1 \
    || { bad "$name: a shard failed: $(tail -2 "$d/plog")"; return; }
  local t1; t1=$(date +%s%N)
  for i in 1 2 3 4; do [ -s "$d/s$i/shard.json" ] || bad "$name: shard $i wrote no shard.json"; done
  [ -e "$d/s1/report.json" ] && bad "$name: a shard wrote report.json (it writes shard.json only)"
  "$tfsim" merge --out "$d/out" "$d"/s1 "$d"/s2 "$d"/s3 "$d"/s4 >"$d/mlog" 2>&1 \
    || { bad "$name: merge failed: $(tail -2 "$d/mlog")"; return; }
  local t2; t2=$(date +%s%N)
  local n
  n=$(same "$d/ref" "$d/out") && ok "$name: 4 shards (GNU parallel, $(( (t1 - t0) / 1000000 )) ms) merged ($(( (t2 - t1) / 1000000 )) ms) = the unsharded run, $n files byte for byte" \
    || bad "$name: merged != unsharded: $n"
  [ -s "$d/out/report.json" ] || [ -s "$d/out/summary.json" ] || bad "$name: no report"
}

# fails_with EXPECTED_TEXT COMMAND...: exit 2, one line on stderr naming the problem, nothing on stdout.
fails_with() {
  local want=$1; shift
  "$@" >"$tmp/o" 2>"$tmp/e"; local rc=$?
  if [ $rc -eq 2 ] && [ "$(wc -l <"$tmp/e")" -eq 1 ] && grep -q -- "$want" "$tmp/e" && grep -q "error: " "$tmp/e"; then
    ok "exit 2, one line: $(cat "$tmp/e")"
  else
    bad "expected exit 2 and one line with '$want' from: $* (rc $rc: $(head -3 "$tmp/e"))"
  fi
}

"$tfgen" sos "$ex/ex7_3.json" --out "$tmp/ex7_3" >/dev/null || bad "tfgen sos ex7_3"

# 1. The basin Monte Carlo of Example 7.3 over two parameter values (items k * samples + s), with figures.
basin=("$tfsim" state "$ex/ex7_3.json" --controller "$tmp/ex7_3/ex7_3.hpp" --param p=0.7,1.3 --basin x1=-2:2,x2=-2:2
       --samples 150 --seed 5 --t-end 20 --threads 1)
sweep basin "${basin[@]}"
$py -c "import json,sys; s=json.load(open('$tmp/basin/out/summary.json')); b=s['basins']; sys.exit(0 if len(b) == 2 and sum(x['converged'] + x['diverged'] + x['slow'] for x in b) == 300 else 1)" \
  && ok "basin: the merged summary counts 2 x 150 samples" || bad "basin: merged sample counts"

# 2. The sensitivity report over 2 plants x 3 gains (6 runs; shard 4 has one, shards 1, 2 two).
sens=("$tfsim" --n 3 --rho 3 --known a0=0 --plant b0=1,a2=1,a1=5 --plant b0=1,a2=1,a1=-1 --gains kappa=0.5,1,1.5
      --t-end 2 --report sensitivity)
sweep sensitivity "${sens[@]}"
$py -c "import json,sys; r=json.load(open('$tmp/sensitivity/out/report.json')); sys.exit(0 if len(r['runs']) == 6 and 'seconds' not in r['sensitivity'] else 1)" \
  && ok "sensitivity: the merged report has the 6 runs, no wall time" || bad "sensitivity: merged runs"

# 3. The building Monte Carlo: 7 draws (shards of 2, 2, 2, 1), relative coordinates, one gain, with CSVs and figures.
bld=("$tfsim" building --coords relative --gains 10 --monte-carlo 7 --seed 3 --threads 1)
sweep building "${bld[@]}"
$py -c "import json,sys; r=json.load(open('$tmp/building/out/report.json')); sys.exit(0 if r['monte_carlo']['draws'] == 7 and 'timing' not in r and 'threads' not in r['setup'] else 1)" \
  && ok "building: the merged report has the 7 draws, no wall time or thread count" || bad "building: merged report"

# Merges that must fail: nothing written.
d=$tmp/basin
fails_with "shard 3/4 missing" "$tfsim" merge --out "$tmp/m1" "$d/s1" "$d/s2" "$d/s4"
fails_with "given twice" "$tfsim" merge --out "$tmp/m2" "$d/s1" "$d/s2" "$d/s2" "$d/s3" "$d/s4"
"${basin[@]}" --tol 2e-3 --shard 2/4 --out "$tmp/foreign" --quiet || bad "foreign shard"
fails_with "another sweep" "$tfsim" merge --out "$tmp/m3" "$d/s1" "$tmp/foreign" "$d/s3" "$d/s4"
fails_with "another sweep" "$tfsim" merge --out "$tmp/m4" "$d/s1" "$tmp/sensitivity/s2" "$d/s3" "$d/s4"
"${basin[@]}" --shard 2/3 --out "$tmp/of3" --quiet || bad "shard of 3"
fails_with "of 4 shards" "$tfsim" merge --out "$tmp/m5" "$d/s1" "$tmp/of3" "$d/s3" "$d/s4"
fails_with "has no shard.json" "$tfsim" merge --out "$tmp/m6" "$d/s1" "$d/s2" "$d/s3" "$d/ref"
# The sweep's meaning, not its spelling: a shard run with the options in
# another order and the problem file as ./../convex/... from another
# directory merges with the others into the same bytes.
d=$tmp/basin
(cd "$ex/../strict" && "$tfsim" state ./../convex/ex7_3.json --threads 1 --t-end 20 --seed 5 --samples 150 \
   --basin x1=-2:2,x2=-2:2 --param p=0.7,1.3 --controller "$tmp/ex7_3/ex7_3.hpp" --shard 3/4 --out "$tmp/reordered" --quiet) \
  || bad "reordered shard"
rm -rf "$d/out"  # the report names its --out: merged again into the same one
"$tfsim" merge --out "$d/out" "$d/s1" "$d/s2" "$tmp/reordered" "$d/s4" >"$tmp/m0log" 2>&1 \
  && n=$(same "$d/ref" "$d/out") && ok "a shard with reordered options and ./ paths merges: $n files byte for byte" \
  || bad "reordered options or ./ paths: $n $(tail -2 "$tmp/m0log")"
# A different sweep is refused naming the setting that differs.
fails_with "another sweep than $d/s1: --tol '2e-3' there, not given in $d/s1" \
  "$tfsim" merge --out "$tmp/m7" "$d/s1" "$tmp/foreign" "$d/s3" "$d/s4"
fails_with "another sweep than $d/s1: a sensitivity sweep there, a basin sweep in $d/s1" \
  "$tfsim" merge --out "$tmp/m8" "$d/s1" "$tmp/sensitivity/s2" "$d/s3" "$d/s4"
# tampered SRC EXPECTED PYTHON: shard 2 of the basin edited by PYTHON (j: its JSON) is refused naming the file and the key.
tampered() {
  local name=$1 want=$2 edit=$3
  rm -rf "$tmp/t_$name"; cp -r "$d/s2" "$tmp/t_$name"
  $py -c "import json; p='$tmp/t_$name/shard.json'; j=json.load(open(p)); $edit; open(p,'w').write(json.dumps(j))"
  fails_with "$tmp/t_$name/shard.json: $want" "$tfsim" merge --out "$tmp/mt_$name" "$d/s1" "$tmp/t_$name" "$d/s3" "$d/s4"
  [ -e "$tmp/mt_$name" ] && bad "the refused merge ($name) wrote its --out"
}
tampered shards '"shards" is not a whole number' "j['shards'] = '4'"
tampered shard '"shard" is not in 1..4' "j['shard'] = 9"
tampered identity '"identity" does not match its settings' "j['identity'] = '0123456789abcdef'"
tampered settings '"identity" does not match its settings' "j['settings'][0] = ['--seed', '6']"
tampered items '"items" is not a list' "j['items'] = {}"
tampered index '"items\[0\].index" 0 is not an item of shard 2/4' "j['items'][0]['index'] = 0"
tampered outcome '"items\[1\].result.outcome" is not what a basin sweep writes' "j['items'][1]['result']['outcome'] = 7"
tampered stats '"items\[2\].result.stats" is not what a basin sweep writes' "j['items'][2]['result']['stats'] = 'x'"
tampered x0 '"items\[3\].result.x0" has 3 values, the other samples 2' "j['items'][3]['result']['x0'].append(1.0)"
tampered noargv '"argv" is missing' "del j['argv']"
rm -rf "$tmp/t_array"; cp -r "$d/s2" "$tmp/t_array"; $py -c "import json; p='$tmp/t_array/shard.json'; j=json.load(open(p)); open(p,'w').write(json.dumps([j]))"
fails_with "$tmp/t_array/shard.json is not a shard file: not a JSON object" "$tfsim" merge --out "$tmp/m11" "$d/s1" "$tmp/t_array" "$d/s3" "$d/s4"
rm -rf "$tmp/t_json"; cp -r "$d/s2" "$tmp/t_json"; head -c 300 "$d/s2/shard.json" >"$tmp/t_json/shard.json"
fails_with "$tmp/t_json/shard.json is not a shard file: not valid JSON (at byte" "$tfsim" merge --out "$tmp/m9" "$d/s1" "$tmp/t_json" "$d/s3" "$d/s4"
grep -q "json.exception" "$tmp/e" && bad "raw library text: $(cat "$tmp/e")"
# A shard whose command no longer runs (its problem file edited away in
# argv, the identity intact): the command's own refusal, and no --out.
rm -rf "$tmp/t_argv"; cp -r "$d/s1" "$tmp/t_argv"
$py -c "import json; p='$tmp/t_argv/shard.json'; j=json.load(open(p)); j['argv'] = [a.replace('ex7_3.json', 'missing.json') for a in j['argv']]; open(p,'w').write(json.dumps(j))"
"$tfsim" merge --out "$tmp/m10" "$tmp/t_argv" "$d/s2" "$d/s3" "$d/s4" >/dev/null 2>&1; rc=$?
[ $rc -eq 2 ] && [ ! -e "$tmp/m10" ] && ok "a merge whose command refuses (exit 2) leaves no --out" || bad "merge with a broken argv: rc $rc, --out left: $(ls "$tmp/m10" 2>/dev/null | head -3)"
for m in m1 m2 m3 m4 m5 m6 m7 m8 m9 m11; do [ -e "$tmp/$m" ] && bad "a failed merge wrote $tmp/$m"; done
ok "no failed merge wrote its --out"

# Bad --shard values and --shard without its sweep: nothing written.
for v in 0/4 5/4 1/0 4 a/b 1/4x -1/4 ""; do
  fails_with "--shard: expected I/N" "${basin[@]}" --shard "$v" --out "$tmp/bad"
done
fails_with "--shard: expected I/N" "${sens[@]}" --shard 3/2 --out "$tmp/bad"
fails_with "--shard: expected I/N" "${bld[@]}" --shard 0/2 --out "$tmp/bad"
fails_with "--shard needs --report sensitivity" "$tfsim" --n 3 --rho 3 --known a0=0 --plant b0=1,a2=1,a1=5 --shard 1/2 --out "$tmp/bad"
fails_with "--shard needs --monte-carlo" "$tfsim" building --shard 1/2 --out "$tmp/bad"
fails_with "--shard needs --basin" "$tfsim" state "$ex/ex7_3.json" --controller "$tmp/ex7_3/ex7_3.hpp" --x0 1,0 --shard 1/2 --out "$tmp/bad"
[ -e "$tmp/bad" ] && bad "a bad --shard wrote its --out" || ok "no bad --shard wrote its --out"

[ $fails -eq 0 ] && echo "all shard tests passed" || { echo "$fails shard test(s) failed"; exit 1; }
