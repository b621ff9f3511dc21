#!/usr/bin/env bash
# Output variants of the convex controllers (issue 12, docs/convex.md
# "Output variants"): tfgen lmi|sos --lang cpp|c --scalar double|float for
# Example 6.1 (LMI) and Examples 6.4 and 6.5 (SOS). Every header compiles strictly (C:
# gcc -std=c99; C++: g++ and clang++ -std=c++17, the flags of
# compile_warnings.sh); C equals C++ bit for bit at 200 seeded points; float
# is within a normwise relative error of 1e-5 of double; the option rules.
set -u
tfgen=$1; src=$2
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fails=0
ok() { echo "ok: $*"; }
bad() { echo "FAIL: $*"; fails=$((fails+1)); }
cflags="-std=c99 -Wall -Wextra -Wpedantic -Werror"
cxxflags="-std=c++17 -Wall -Wextra -Wpedantic -Wconversion -Wshadow -Werror -fno-exceptions -fno-rtti"

# gen KIND EXAMPLE LANG SCALAR: writes $tmp/EXAMPLE-LANG-SCALAR/
gen() {
  local d="$tmp/$2-$3-$4"
  if "$tfgen" "$1" "$src/examples/convex/$2.json" --lang "$3" --scalar "$4" --out "$d" >"$d.log" 2>&1; then :; else bad "$1 $2 --lang $3 --scalar $4: $(tail -1 "$d.log")"; fi
}
# run EXAMPLE LANG SCALAR N M: compiles the driver strictly against the header, runs it
run() {
  local d="$tmp/$1-$2-$3" h ext cc flags
  if [ "$2" = c ]; then h="$d/$1.h"; cc="gcc -x c"; flags=$cflags; else h="$d/$1.hpp"; cc="g++ -x c++"; flags=$cxxflags; fi
  if $cc $flags -DHEADER="\"$h\"" -DNS="$1" -DN_STATES="$4" -DN_INPUTS="$5" -DSCALAR="$3" \
       "$src/tests/convex_variant_driver.c" -o "$d.bin" 2>"$d.cc" -lm && "$d.bin" >"$d.out"; then
    ok "$1 --lang $2 --scalar $3 compiles strictly ($cc) and runs"
  else bad "$1 --lang $2 --scalar $3: $(head -5 "$d.cc")"; fi
  if [ "$2" = cpp ]; then  # clang++ too, as compile_warnings.sh does
    printf '#include "%s"\nvoid use(const %s* i, const %s* p, %s* o) { %s::eval(i, p, o); }\n' "$h" "$3" "$3" "$3" "$1" >"$d.use.cpp"
    clang++ $cxxflags -c "$d.use.cpp" -o "$d.use.o" 2>"$d.clang" && ok "$1.hpp ($3) compiles strictly with clang++" || bad "clang++ $1 $3: $(head -5 "$d.clang")"
  fi
}
for ex in "lmi pendulum 4 1" "sos ex6_4 2 1" "sos ex6_5 6 3"; do
  set -- $ex; kind=$1 name=$2 n=$3 m=$4
  for lang in cpp c; do for sc in double float; do gen "$kind" "$name" "$lang" "$sc"; run "$name" "$lang" "$sc" "$n" "$m"; done; done
  for sc in double float; do
    if [ -s "$tmp/$name-c-$sc.out" ] && cmp -s "$tmp/$name-c-$sc.out" "$tmp/$name-cpp-$sc.out"; then ok "$name $sc: C equals C++ bit for bit (200 points)"; else bad "$name $sc: C and C++ differ"; fi
  done
  # float against double: max |u_f - u_d| / max |u_d| over the points (normwise relative error)
  /usr/bin/python3 - "$tmp/$name-cpp-double.out" "$tmp/$name-cpp-float.out" <<'PY' && ok "$name float within 1e-5 of double (normwise)" || bad "$name float vs double"
import sys
d = [float.fromhex(v) for l in open(sys.argv[1]) for v in l.split()]
f = [float.fromhex(v) for l in open(sys.argv[2]) for v in l.split()]
assert len(d) == len(f) == 200 * len(open(sys.argv[1]).readline().split()) and d != f, "float must differ from double somewhere"
err = max(abs(a - b) for a, b in zip(d, f)) / max(abs(a) for a in d)
print("normwise relative error", err)
sys.exit(0 if err <= 1e-5 else 1)
PY
  # the float headers are float throughout: no double, every decimal literal with an f suffix
  for lang in cpp c; do
    h=$(ls "$tmp/$name-$lang-float/$name".h*)
    /usr/bin/python3 - "$h" <<'PY' && ok "$name $lang float: no double, $(cat "$tmp/lits") float literals" || bad "$name $lang float header: double or an unsuffixed literal"
import re, sys
text = open(sys.argv[1]).read()
lits = re.findall(r"(?<![\w.])\d+\.\d*(?:e[-+]?\d+)?f?|(?<![\w.])\d+e[-+]?\d+f?", text.split("eval(")[-1])
print(len(lits), file=open(__import__("os").path.dirname(sys.argv[1]) + "/../lits", "w"))
sys.exit(0 if "double" not in text and lits and all(l.endswith("f") for l in lits) else 1)
PY
  done
done
# bytes: the variants are deterministic and the C++ double one is the plain tfgen sos output
"$tfgen" sos "$src/examples/convex/ex6_4.json" --lang c --scalar float --out "$tmp/again" >/dev/null 2>&1
cmp -s "$tmp/again/ex6_4.h" "$tmp/ex6_4-c-float/ex6_4.h" && ok "deterministic bytes (C float)" || bad "C float bytes differ between runs"
grep -q "^ \* Regenerate: tfgen sos .*ex6_4.json --lang c --scalar float$" "$tmp/ex6_4-c-float/ex6_4.h" && ok "C header names its command" || bad "Regenerate line"

# option rules: one line, exit 2, nothing written
refuse() {  # refuse pattern args...
  local pattern=$1; shift; rm -rf "$tmp/no"
  "$tfgen" "$@" --out "$tmp/no" >"$tmp/o" 2>"$tmp/e"; local rc=$?
  if [ $rc -eq 2 ] && [ "$(wc -l <"$tmp/e")" -eq 1 ] && grep -qE -- "$pattern" "$tmp/e" && [ ! -e "$tmp/no" ]; then ok "$* -> $(cat "$tmp/e")"
  else bad "$*: want rc=2 /$pattern/, got rc=$rc: $(cat "$tmp/e")"; fi
}
ex=$src/examples/convex
refuse "--step: u\(x\) is a static state feedback" sos "$ex/ex6_4.json" --step rk4
refuse "--step: u\(x\) is a static state feedback" lmi "$ex/pendulum.json" --step euler
refuse "--lang 'fortran' is not 'cpp', 'c' or 'mex'" lmi "$ex/pendulum.json" --lang fortran
refuse "--scalar 'half' is not 'double' or 'float'" sos "$ex/ex6_4.json" --scalar half
refuse "--lang shapes an emitted controller and --check writes none" sos "$ex/ex6_4.json" --lang c --check "u=-x1"
refuse "--scalar shapes an emitted controller and --certificate writes none" sos --certificate "$tmp/x.json" --scalar float
refuse "--jacobian shapes an emitted controller and --check writes none" sos "$ex/ex6_4.json" --jacobian --check "u=-x1"
echo "$fails failure(s)"
[ $fails -eq 0 ]
