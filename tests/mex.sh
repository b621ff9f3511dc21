#!/usr/bin/env bash
# CTest mex (issue 16 part 1, docs/matlab.md): tfgen --lang mex for every kind
# of controller, built with mkoctfile --mex and run in GNU Octave:
#  - the MEX result equals the C++ eval bit for bit at seeded points
#    (tests/mex/driver.cpp against NAME.hpp, tests/mex/check_bits.m);
#  - every bad argument is an Octave error with its identifier (bad_args.m);
#  - Chapter 5's loop in Octave with ode45 agrees with tfsim to 1e-6 in y (ch5_loop.m);
#  - NAME.h and NAME_mex.c compile strictly (C99, -Werror).
# Skips (exit 77) only when mkoctfile or octave-cli is missing.
#   mex.sh TFGEN TFSIM SOURCE_DIR WORK_DIR
set -u
tfgen=$1; tfsim=$2; src=$3; work=$4
if ! command -v mkoctfile >/dev/null || ! command -v octave-cli >/dev/null; then
  echo "mex: SKIP: mkoctfile or octave-cli not found (scripts/setup.sh --tests installs octave and liboctave-dev)"
  exit 77
fi
rm -rf "$work"; mkdir -p "$work"
cxx=${CXX:-c++}; cc=${CC:-cc}
strict="-Wall -Wextra -Wpedantic -Wconversion -Wshadow -Werror"
octave_inc=$(mkoctfile -p INCFLAGS)
fails=0
ok() { echo "ok: $*"; }
bad() { echo "FAIL: $*"; fails=$((fails+1)); }
# Octave 7 prints "ignoring const execution_exception" at exit; it is noise.
octave_run() { octave-cli --no-init-file --no-history --eval "$1" 2> >(grep -v 'ignoring const execution_exception' >&2); }

# check ID SEED TFGEN_ARGS...: generate --lang mex and --lang cpp, compare, bad
# arguments. ID is the controller's name (--name in ARGS, or the problem file's).
check() {
  local id=$1 seed=$2; shift 2
  local d=$work/$id
  mkdir -p "$d"
  if ! "$tfgen" "$@" --lang mex --out "$d/mex" >"$d/gen.txt" 2>&1 ||
     ! "$tfgen" "$@" --out "$d/cpp" >>"$d/gen.txt" 2>&1; then
    bad "$id: tfgen $*: $(tail -1 "$d/gen.txt")"; return
  fi
  local f
  for f in "$id.h" "${id}_mex.c" "${id}_slots.m" "$id.json"; do
    [ -f "$d/mex/$f" ] || { bad "$id: --lang mex wrote no $f"; return; }
  done
  [ ! -e "$d/mex/$id.hpp" ] || bad "$id: --lang mex also wrote $id.hpp"
  # Deterministic: a second run writes the same bytes.
  "$tfgen" "$@" --lang mex --out "$d/mex2" >/dev/null 2>&1
  if diff -r "$d/mex" "$d/mex2" >/dev/null; then ok "$id: a second run writes the same bytes"; else bad "$id: not deterministic"; fi
  # The C header is the --lang c header but for its Regenerate line.
  "$tfgen" "$@" --lang c --out "$d/c" >/dev/null 2>&1
  if diff <(grep -v 'Regenerate:' "$d/c/$id.h") <(grep -v 'Regenerate:' "$d/mex/$id.h") >/dev/null &&
     grep -q -- '--lang mex' "$d/mex/$id.h"; then ok "$id: $id.h is the --lang c header (Regenerate: ... --lang mex)"
  else bad "$id: $id.h differs from --lang c"; fi
  if echo "#include \"$id.h\"" | $cc -std=c99 $strict -I"$d/mex" -x c -fsyntax-only - 2>"$d/strict.txt" &&
     $cc -std=c99 $strict -Wno-pedantic $octave_inc -I"$d/mex" -fsyntax-only "$d/mex/${id}_mex.c" 2>>"$d/strict.txt"
  then ok "$id: $id.h and ${id}_mex.c compile strictly (C99, -Werror)"; else bad "$id: strict compile: $(head -3 "$d/strict.txt")"; fi
  if ! (cd "$d/mex" && mkoctfile --mex -o "$id" "${id}_mex.c") >"$d/mkoct.txt" 2>&1; then
    bad "$id: mkoctfile --mex: $(head -3 "$d/mkoct.txt")"; return
  fi
  if ! $cxx -std=c++17 -O2 -include "$d/cpp/$id.hpp" -DTFGEN_NS="$id" "$src/tests/mex/driver.cpp" -o "$d/driver" 2>"$d/driver.txt" ||
     ! "$d/driver" "$d/points.bin" 200 "$seed"; then
    bad "$id: the C++ driver: $(head -3 "$d/driver.txt")"; return
  fi
  if octave_run "addpath('$src/tests/mex'); addpath('$d/mex'); check_bits('$id', '$d/points.bin', '$d/mex/$id.json'); bad_args('$id');" >"$d/octave.txt" 2>&1
  then ok "$(tr '\n' ';' <"$d/octave.txt")"; else bad "$id: octave: $(tail -3 "$d/octave.txt")"; fi
}

check lin_n3 1 --n 3 --rho 3 --known a0=0 --name lin_n3
check lin_n4_m2 2 --n 4 --rho 2 --name lin_n4_m2
check rob_n4_m2 3 --n 4 --rho 2 --design robust --name rob_n4_m2
check rob_n3 4 --n 3 --rho 3 --known a0=0 --design robust --name rob_n3
check pendulum 5 lmi "$src/examples/convex/pendulum.json"
check ex6_4 6 sos "$src/examples/convex/ex6_4.json"
check ex6_5 7 sos "$src/examples/convex/ex6_5.json"
check rational 8 sos "$src/examples/convex/rational.json"
check kkk_x1sq 9 strict "$src/examples/strict/kkk_x1sq.json"
check dc_motor 10 strict "$src/examples/strict/dc_motor.json"
check strict_pendulum 11 strict "$src/examples/strict/pendulum.json" --name strict_pendulum

# Chapter 5's loop: ode45 in Octave around the MEX against tfsim, 4 s.
ch5=$work/ch5
if "$tfsim" --n 3 --rho 3 --known a0=0 --plant b0=1,a2=1,a1=5 --gains kappa=0.5 --t-end 4 --out "$ch5/run" \
     --no-plots --quiet --cache "${TFGEN_CACHE_DIR:-$work/cache}" >"$work/tfsim.txt" 2>&1 &&
   octave_run "addpath('$src/tests/mex'); addpath('$work/lin_n3/mex'); ch5_loop('lin_n3', '$ch5/run/trajectory.csv');" >"$work/ch5.txt" 2>&1
then ok "$(cat "$work/ch5.txt")"; else bad "ch5 loop: $(tail -n 3 "$work/tfsim.txt" 2>&1; tail -n 3 "$work/ch5.txt" 2>&1)"; fi

# Option rules: MEX is double (tfgen, tfgen lmi, tfgen strict).
for args in "--n 3 --rho 3 --lang mex --scalar float" "lmi $src/examples/convex/pendulum.json --lang mex --scalar float" \
            "strict $src/examples/strict/kkk_x1sq.json --lang mex --scalar float"; do
  out=$("$tfgen" $args --out "$work/none" 2>&1); rc=$?
  if [ $rc -eq 2 ] && echo "$out" | grep -q -- "--lang mex and --scalar float contradict" && [ ! -e "$work/none" ]; then
    ok "tfgen $args: exit 2, one line, nothing written"
  else bad "tfgen $args: rc=$rc $out"; fi
done

# The rule for names with --lang mex (emit/names.hpp): a MATLAB/Octave keyword
# or a builtin the function would shadow is refused in every front end, one
# line naming the key, nothing written; a name near them is callable.
printf '{"name": "end", "states": ["x1", "x2"], "inputs": ["u"], "f": ["x2", "0"], "g": [["0"], ["1"]]}\n' >"$work/end.json"
printf '{"name": "disp", "states": ["x1"], "theta": ["t"], "phi": [["x1"]]}\n' >"$work/disp.json"
while IFS='|' read -r want args; do
  out=$("$tfgen" $args --lang mex --out "$work/none" 2>&1); rc=$?
  if [ $rc -eq 2 ] && [ "$(echo "$out" | wc -l)" -eq 1 ] && echo "$out" | grep -qE -- "$want" && [ ! -e "$work/none" ]; then
    ok "tfgen $args --lang mex: $out"
  else bad "tfgen $args --lang mex: rc=$rc $out"; fi
done <<TABLE
--name 'end' is a MATLAB/Octave keyword|--n 3 --rho 3 --name end
--name 'function' is a MATLAB/Octave keyword|--n 3 --rho 3 --name function
--name 'disp' is a MATLAB/Octave builtin|--n 3 --rho 3 --name disp
--name 'zeros' is a MATLAB/Octave builtin|--n 3 --rho 3 --name zeros
end.json: name: 'end' is a MATLAB/Octave keyword|lmi $work/end.json
disp.json: name: 'disp' is a MATLAB/Octave builtin|strict $work/disp.json
--name 'size' is a MATLAB/Octave builtin|strict $work/disp.json --name size
TABLE
check end_disp 12 --n 2 --rho 1 --name end_disp

[ $fails -eq 0 ] && echo "mex: all passed" || echo "mex: $fails failed"
[ $fails -eq 0 ]
