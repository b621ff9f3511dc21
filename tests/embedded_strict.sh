#!/usr/bin/env bash
# Embedded variants (issue 6) under the strictest flags, for several plants:
#   - C: gcc and clang, -std=c99 -Wall -Wextra -Wpedantic -Werror (plus
#     -Wshadow -Wconversion -Wdouble-promotion -Wstrict-prototypes
#     -Wmissing-prototypes), -O0/-O2/-Os; the object's undefined symbols are
#     all libm's (no heap, no libc, nothing else);
#   - C++: g++ and clang++, -std=c++17 ... -fno-exceptions -fno-rtti; the
#     object's undefined symbols are all libm's, and a program calling
#     step() links with the C driver (gcc, no libstdc++).
# -Wdouble-promotion on the float variants proves there is no double
# arithmetic in them (float literals and float math throughout).
#   - with -ffast-math, -ffinite-math-only or -Ofast the step headers must
#     not compile (their #error), C and C++.
set -u
tfgen=$1
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fails=0; count=0
fail() { echo "FAIL: $*"; fails=$((fails+1)); }

libm=$(gcc -print-file-name=libm.so.6)
[ -e "$libm" ] || libm=$(ls /lib/*/libm.so.6 /usr/lib/*/libm.so.6 2>/dev/null | head -1)
nm -D --defined-only "$libm" | awk '{print $NF}' | sed 's/@.*//' | sort -u > "$tmp/libm.syms"
[ -s "$tmp/libm.syms" ] || { echo "cannot read libm's symbols from '$libm'"; exit 1; }

# Undefined symbols of an object that libm does not define.
foreign() { nm -u "$1" | awk '{print $NF}' | sed 's/@.*//' | sort -u | comm -23 - "$tmp/libm.syms"; }

cflags="-std=c99 -Wall -Wextra -Wpedantic -Werror -Wshadow -Wconversion -Wdouble-promotion -Wstrict-prototypes -Wmissing-prototypes"
cxxflags="-std=c++17 -Wall -Wextra -Wpedantic -Werror -Wshadow -Wconversion -Wdouble-promotion -fno-exceptions -fno-rtti"

# (name, tfgen arguments): n = 1..5 and 10, m = 0..9, known coefficients.
# n = 10, m = 9 has the largest state (41 entries): long runs of stores are
# where compilers like to call memset and memcpy.
cases=(
  "e31|--n 3 --rho 3 --known a0=0"
  "e33|--n 3 --rho 3"
  "e11|--n 1 --rho 1"
  "e21|--n 2 --rho 1"
  "e42|--n 4 --rho 2"
  "e53|--n 5 --rho 3 --known b0=2,a0=1/2"
  "e10|--n 10 --rho 1"
)
for c in "${cases[@]}"; do
  id=${c%%|*}; args=${c#*|}
  for scalar in double float; do
    name=${id}_${scalar:0:1}
    dir="$tmp/$name"
    # shellcheck disable=SC2086
    if ! $tfgen $args --name "$name" --lang c --scalar "$scalar" --step rk4 --out "$dir" >/dev/null ||
       ! $tfgen $args --name "$name" --scalar "$scalar" --step euler --out "$dir" >/dev/null; then
      fail "tfgen $args --scalar $scalar"; continue
    fi
    T=$scalar
    cat > "$dir/use.c" <<EOF
#include "${name}_step.h"
void use_eval(const $T* in, const $T* par, $T* out);
$T use_step(${name}_state* s, $T y, const $T* yr, const $T* par, $T dt);
void use_init(${name}_state* s, const $T* theta_hat0);
const char* use_names(int i);
void use_eval(const $T* in, const $T* par, $T* out) { ${name}_eval(in, par, out); }
void use_init(${name}_state* s, const $T* theta_hat0) { ${name}_init(s, theta_hat0, 1); ${name}_init(s, 0, 1); }
$T use_step(${name}_state* s, $T y, const $T* yr, const $T* par, $T dt) {
  return ${name}_step(s, y, yr, par, dt) + ${name}_step_euler(s, y, yr, par, dt) + ${name}_step_rk4(s, y, yr, par, dt);
}
const char* use_names(int i) { return ${name}_in_name(i) ? ${name}_par_name(i) : ${name}_out_name(i); }
EOF
    for cc in gcc clang; do
      for opt in -O0 -O2 -O3 -Os; do
        count=$((count+1))
        if ! $cc $cflags $opt -c "$dir/use.c" -I"$dir" -o "$dir/use.o" 2>"$tmp/err"; then
          fail "$cc $opt C $name"; head -5 "$tmp/err"; continue
        fi
        extra=$(foreign "$dir/use.o")
        [ -z "$extra" ] || fail "$cc $opt C $name: undefined symbols outside libm: $extra"
      done
    done
    cat > "$dir/use.cpp" <<EOF
#include "${name}_step.hpp"
$T use_step(${name}::State& s, $T y, const $T* yr, const $T* par, $T dt) {
  return ${name}::step(s, y, yr, par, dt) + ${name}::step_euler(s, y, yr, par, dt) + ${name}::step_rk4(s, y, yr, par, dt);
}
EOF
    cat > "$dir/main.cpp" <<EOF
#include "${name}_step.hpp"
$T use_step(${name}::State& s, $T y, const $T* yr, const $T* par, $T dt);
int main() {
  ${name}::State s;
  ${name}::init(s, nullptr, 1);
  $T yr[${name}::RHO + 1] = {}, par[${name}::N_PAR];
  for ($T& p : par) p = $T(0.5);
  double binom = 1, two = 1;  // K(s) = (s + 2)^N
  for (int i = 0; i < ${name}::N; ++i) {
    binom = binom * (${name}::N - i) / (i + 1);
    two *= 2;
    par[i] = $T(binom * two);
  }
  use_step(s, $T(0.1), yr, par, $T(1e-3));
  return s.status == ${name}::STATUS_OK ? 0 : 1;
}
EOF
    for cxx in g++ clang++; do
      for opt in -O0 -O2; do
        count=$((count+1))
        if ! $cxx $cxxflags $opt -c "$dir/use.cpp" -I"$dir" -o "$dir/use_cpp.o" 2>"$tmp/err" ||
           ! $cxx $cxxflags $opt -c "$dir/main.cpp" -I"$dir" -o "$dir/main_cpp.o" 2>>"$tmp/err"; then
          fail "$cxx $opt C++ $name"; head -5 "$tmp/err"; continue
        fi
        extra=$(foreign "$dir/use_cpp.o")
        [ -z "$extra" ] || fail "$cxx $opt C++ $name: undefined symbols outside libm: $extra"
        # Linked by the C driver: no libstdc++, no libsupc++.
        if ! gcc "$dir/use_cpp.o" "$dir/main_cpp.o" -lm -o "$dir/prog" 2>"$tmp/err"; then
          fail "$cxx $opt C++ $name does not link without libstdc++"; head -5 "$tmp/err"
        elif ! "$dir/prog"; then
          fail "$cxx $opt C++ $name: step did not return STATUS_OK"
        fi
      done
    done
  done
done
# The step refuses -ffast-math and -ffinite-math-only (they fold isfinite()
# to 1, so a NaN y would return u = NaN with STATUS_OK): each compile must
# fail with the step header's #error, in C and C++, double and float.
refused=0
for name in e31_d e31_f e42_d; do
  dir="$tmp/$name"
  [ -f "$dir/use.c" ] || { fail "no $name to compile with -ffast-math"; continue; }
  for flag in -ffast-math -ffinite-math-only -Ofast; do
    for cc in gcc clang g++ clang++; do
      case $cc in *++) src=use.cpp; flags=$cxxflags; hdr=${name}_step.hpp ;; *) src=use.c; flags=$cflags; hdr=${name}_step.h ;; esac
      # shellcheck disable=SC2086
      if $cc $flags -O2 $flag -c "$dir/$src" -I"$dir" -o "$dir/fast.o" 2>"$tmp/err"; then
        fail "$cc $flag $name: compiled, but the step must refuse $flag"
      elif ! grep -q "$hdr: -ffast-math/-ffinite-math-only remove" "$tmp/err"; then
        fail "$cc $flag $name: failed without the step's #error:"; head -5 "$tmp/err"
      else
        refused=$((refused+1))
      fi
    done
  done
done
echo "the step refused $refused -ffast-math/-ffinite-math-only/-Ofast compiles"
echo "compiled $count variant/compiler/optimisation combinations, $fails failed"
[ $fails -eq 0 ]
