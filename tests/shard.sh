#!/usr/bin/env bash
# Sharded sweeps (issue 16 part 2, docs/scale-out.md): each of the three
# sweeps (tfsim --report sensitivity, tfsim building --monte-carlo, tfsim
# state --basin) run unsharded and as 4 shards through GNU parallel, then
# `tfsim merge`d into the same --out: every report file is the same bytes
# (report.json, report.md, CSVs, figure scripts and PNGs); merging with a
# missing, a duplicated or a foreign shard, or shards of another N, fails
# with exit 2 and one line and writes nothing; bad --shard values, and
# --shard without its sweep, exit 2 with one line.
set -u
tfgen=$1; tfsim=$2; src=$3
py=/usr/bin/python3
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
export TFGEN_CACHE_DIR=$tmp/cache
ex=$src/examples/convex
fails=0
ok() { echo "ok: $*"; }
bad() { echo "FAIL: $*"; fails=$((fails+1)); }
command -v parallel >/dev/null || { echo "FAIL: GNU parallel is not installed (scripts/setup.sh)"; exit 1; }

# same REF OUT: the two trees hold the same files with the same bytes, but
# timing.json (wall times, by design) and in the sensitivity report's run
# directories the keys of summary.json that describe the process that ran
# the run: its wall times, the compile cache's hit and the absolute path of
# the controller header it loaded (in that shard's --out).
same() {
  $py - "$1" "$2" <<'EOF'
import json, os, sys
ref, out = sys.argv[1], sys.argv[2]
def files(root):
    return sorted(os.path.relpath(os.path.join(d, f), root) for d, _, fs in os.walk(root) for f in fs)
a, b = files(ref), files(out)
if a != b:
    print("files differ:", sorted(set(a) ^ set(b))); sys.exit(1)
def summary(path):  # a run of the sensitivity report: without what describes its process
    j = json.load(open(path))
    for k in ("wall_seconds", "sim_seconds_per_wall_second"): j.get("run", {}).pop(k, None)
    for k in ("cache_hit", "compile_seconds", "header"): j.get("controller", {}).pop(k, None)
    return j
n = 0
for f in a:
    if os.path.basename(f) == "timing.json": continue
    p, q = os.path.join(ref, f), os.path.join(out, f)
    if os.path.basename(f) == "summary.json" and os.path.exists(os.path.join(os.path.dirname(p), "sensitivity.csv")):
        if summary(p) != summary(q): print("differs:", f); sys.exit(1)
    elif open(p, "rb").read() != open(q, "rb").read():
        print("differs:", f); sys.exit(1)
    n += 1
print(n)
EOF
}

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
for m in m1 m2 m3 m4 m5 m6; do [ -e "$tmp/$m" ] && bad "a failed merge wrote $tmp/$m"; done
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
