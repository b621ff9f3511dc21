#!/usr/bin/env bash
# tfgen_add_controller(NAME PROBLEM FILE KIND lmi|sos|strict ...): the controllers
# built by CMake (tests/convex_add_controller.c) against the exact
# coefficients of their manifests; and its argument rules, at configure time
# of a scratch project; the build fails unless the controller is certified.
# Args: the test program, ex6_4.json, pendulum.json, the source tree, tfgen.
set -u
"$1" >/tmp/convex_add_controller.$$ || { echo "FAIL: program"; exit 1; }
/usr/bin/python3 - /tmp/convex_add_controller.$$ "$2" "$3" <<'PY'; rc=$?
import json, struct, sys
from fractions import Fraction as Fr
rows = [[float.fromhex(v) for v in l.split()] for l in open(sys.argv[1])]
sos = json.load(open(sys.argv[2])); lmi = json.load(open(sys.argv[3]))
assert sos["certificate"]["certified"] == "exact" and sos["lang"] == "c" and sos["scalar"] == "float"
coef = [(Fr(e["exact"]), e["monomial"]) for e in sos["controller"]["coefficients"]]
K = [Fr(v) for v in lmi["controller"]["K_exact"][0]]
def mono(m, x):
    p = 1.0
    for f in m.split("*"):
        v, _, e = f.partition("^"); p *= x[int(v[1:]) - 1] ** int(e or 1)
    return p
worst_f = worst_d = 0
for x1, x2, x3, x4, uf, ud in rows:
    xf = [struct.unpack("f", struct.pack("f", v))[0] for v in (x1, x2)]   # the float the C program read
    u_sos = sum(float(c) * mono(m, xf) for c, m in coef)
    u_lmi = sum(float(k) * v for k, v in zip(K, (x1, x2, x3, x4)))
    worst_f = max(worst_f, abs(uf - u_sos) / (1 + abs(u_sos)))
    worst_d = max(worst_d, abs(ud - u_lmi) / (1 + abs(u_lmi)))
print(f"{len(rows)} points: ex6_4 (C float) max relative error {worst_f:.3g}, pendulum (C double) {worst_d:.3g}")
sys.exit(0 if len(rows) == 50 and worst_f < 1e-5 and worst_d < 1e-12 else 1)
PY
rm -f /tmp/convex_add_controller.$$
[ $rc -eq 0 ] && echo "ok: built controllers" || echo "FAIL: built controllers"
# refuse PATTERN ARGS...: configuring tfgen_add_controller(ARGS) fails, naming the rule
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
refuse() {
  local pattern=$1; shift
  printf 'cmake_minimum_required(VERSION 3.18)\nproject(t LANGUAGES NONE)\ninclude(%s/cmake/tfgenAddController.cmake)\nset_property(GLOBAL PROPERTY TFGEN_COMMAND true)\ntfgen_add_controller(%s)\n' "$src" "$*" >"$tmp/CMakeLists.txt"
  rm -rf "$tmp/b"
  if cmake -S "$tmp" -B "$tmp/b" >"$tmp/log" 2>&1; then echo "FAIL: configured: $*"; rc=1
  elif tr '\n' ' ' <"$tmp/log" | tr -s ' ' | grep -qE -- "$pattern"; then echo "ok: refused: $*"
  else echo "FAIL: $*: $(head -5 "$tmp/log")"; rc=1; fi
}
src=$4; ex=$src/examples/convex
refuse "STEP does not apply to a PROBLEM file" "ex6_4 PROBLEM $ex/ex6_4.json KIND sos STEP rk4"
refuse "N does not apply to a PROBLEM file" "ex6_4 PROBLEM $ex/ex6_4.json KIND sos N 2"
refuse "PROBLEM needs KIND lmi, KIND sos or KIND strict" "ex6_4 PROBLEM $ex/ex6_4.json"
refuse "PLANT does not apply to a PROBLEM file of KIND lmi or sos" "ex6_4 PROBLEM $ex/ex6_4.json KIND sos PLANT"
refuse "N does not apply to a strict-feedback PROBLEM file" "kkk PROBLEM $src/examples/strict/kkk_x1sq.json KIND strict N 3"
refuse "unknown arguments: FOO" "kkk PROBLEM $src/examples/strict/kkk_x1sq.json KIND strict FOO"
refuse "the problem file's \"name\" is 'ex6_4', not 'other'" "other PROBLEM $ex/ex6_4.json KIND sos"

# build NAME FILE [KIND]: builds tfgen_add_controller(NAME PROBLEM FILE KIND sos|KIND) in a scratch
# project with the real tfgen ($5); rc of the build in brc, its log in $tmp/blog.
build() {
  printf 'cmake_minimum_required(VERSION 3.18)\nproject(t LANGUAGES NONE)\ninclude(%s/cmake/tfgenAddController.cmake)\nset_property(GLOBAL PROPERTY TFGEN_COMMAND %s)\ntfgen_add_controller(%s PROBLEM %s KIND %s LANG c)\n' \
    "$src" "$tfgen" "$1" "$2" "${3:-sos}" >"$tmp/CMakeLists.txt"
  rm -rf "$tmp/b"
  cmake -S "$tmp" -B "$tmp/b" >"$tmp/blog" 2>&1 && cmake --build "$tmp/b" --target "$1_tfgen" >>"$tmp/blog" 2>&1; brc=$?
}
tfgen=$5
# The build fails unless the controller is certified, and leaves no header behind.
/usr/bin/python3 - "$ex/ex6_4.json" "$tmp/unc.json" "$ex/pendulum.json" "$tmp/p10k.json" <<'PY'
import json, sys
d = json.load(open(sys.argv[1])); d["name"] = "unc"; d["f"] = ["x1", "0"]; d["density"]["b"] = "x1^2 + x2^2"
d["density"]["c"]["degrees"] = [1]; json.dump(d, open(sys.argv[2], "w"))   # x1' = x1 is not controllable
# numerical only: K with ||K|| ~ 1e16 whose Lyapunov inequality fails exactly (tests/convex_verdicts.sh;
# sos no longer writes a numerical-only controller: it ends not established before writing)
d = json.load(open(sys.argv[3])); d["lmi"]["decay"] = 10000; d["lmi"]["objective"] = "feasibility"; json.dump(d, open(sys.argv[4], "w"))
PY
build unc "$tmp/unc.json"
if [ $brc -ne 0 ] && tr '\n' ' ' <"$tmp/blog" | tr -s ' ' | grep -q "tfgen_add_controller(unc): no certified controller (tfgen: not established)" \
   && [ ! -e "$tmp/b/tfgen/unc/unc.h" ]; then echo "ok: build fails without a certified controller (not established)"
else echo "FAIL: uncontrollable problem: brc=$brc $(tail -5 "$tmp/blog")"; rc=1; fi
"$tfgen" lmi "$tmp/p10k.json" --out "$tmp/p10k" >/dev/null 2>&1; trc=$?
build pendulum "$tmp/p10k.json" lmi
if [ $trc -eq 3 ] && grep -q '"certified": "numerical"' "$tmp/p10k/pendulum.json" && [ $brc -ne 0 ] \
   && tr '\n' ' ' <"$tmp/blog" | tr -s ' ' | grep -q "tfgen_add_controller(pendulum): no certified controller (tfgen: not established)" \
   && [ ! -e "$tmp/b/tfgen/pendulum/pendulum.h" ] && [ ! -e "$tmp/b/tfgen/pendulum/pendulum.json" ]; then
  echo "ok: numerical only (tfgen exit 3, files written, manifest numerical): the build fails and removes them"
else echo "FAIL: lmi decay 10000: tfgen rc=$trc build rc=$brc $(tail -5 "$tmp/blog")"; rc=1; fi
build ex6_4 "$ex/ex6_4.json"
if [ $brc -eq 0 ] && [ -e "$tmp/b/tfgen/ex6_4/ex6_4.h" ]; then echo "ok: certified: the build succeeds"; else echo "FAIL: ex6_4 build: $(tail -5 "$tmp/blog")"; rc=1; fi
exit $rc
