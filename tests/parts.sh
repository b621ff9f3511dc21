#!/usr/bin/env bash
# Long bodies printed as part functions (codegen/emit/parts.hpp): eval and
# jacobian compute the same numbers, bit for bit, as one function
# (TFGEN_PART_LINES=0), by default (parts of 200 above 1000 assignments),
# with parts of 200 above 200 and with parts of 7
# assignments (many parts, every value through mid, slots reused); in C++,
# C double (the robust design: its function variables pass through mid) and
# C float, compiled under strict warnings; two C headers with the same body
# share its parts in one translation unit.
# Usage: parts.sh TFGEN
set -u
tfgen=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fails=0
pass() { echo "PASS: $*"; }
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }
# gen LINES NAME ARGS...: $tmp/NAME.h(pp) with TFGEN_PART_LINES=LINES.
gen() {
  local lines=$1 name=$2; shift 2
  TFGEN_PART_LINES=$lines "$tfgen" --n 3 --rho 3 --jacobian --name "$name" "$@" --out "$tmp" >/dev/null \
    || fail "tfgen $* (TFGEN_PART_LINES=$lines)"
}
parts() { grep -c '_part[0-9]*(const' "$1"; }
for L in 0 200 7; do
  gen $L p$L --design robust
  gen $L c$L --design robust --lang c
  gen $L f$L --lang c --scalar float
done
gen 200 cb200 --design robust --lang c
gen "" pd --design robust   # the default: parts of 200 above 1000 assignments
gen "" id                   # n = rho = 3 ideal: both bodies under 1000
[ "$(parts "$tmp/p0.hpp")" -eq 0 ] && pass "TFGEN_PART_LINES=0: one function" || fail "TFGEN_PART_LINES=0 has parts"
for h in p200.hpp c200.h f200.h; do
  n=$(parts "$tmp/$h"); [ "$n" -ge 2 ] && pass "$h: $n parts" || fail "$h: $n parts (want 2 or more)"
done
n=$(parts "$tmp/pd.hpp"); [ "$n" -ge 2 ] && pass "default, robust n = rho = 3: $n parts (its jacobian)" || fail "default robust: $n parts"
n=$(parts "$tmp/id.hpp"); [ "$n" -eq 0 ] && pass "default, ideal n = rho = 3: one function each" || fail "default ideal: $n parts"
n7=$(parts "$tmp/p7.hpp"); n200=$(parts "$tmp/p200.hpp")
[ "$n7" -gt $((10 * n200)) ] && pass "parts of 7: $n7 parts" || fail "parts of 7: $n7 parts, of 200: $n200"
grep -q 'mid\[[0-9]*\] = sigma_theta_d0;' "$tmp/p7.hpp" && pass "the robust design's function variables pass through mid" \
  || fail "no function variable in mid"

strict="-Wall -Wextra -Wpedantic -Wconversion -Wshadow -Werror -O1"
cat >"$tmp/cpp.cpp" <<'EOF'
#include "p0.hpp"
#include "p200.hpp"
#include "p7.hpp"
#include "pd.hpp"
#include <cstdio>
#include <cstring>
#include <random>
int main() {
  std::mt19937 g(20261218);
  std::uniform_real_distribution<double> u(0.1, 1.5);
  double in[p0::N_IN], par[p0::N_PAR], o[4][p0::N_OUT], j[4][p0::N_JAC];
  int bad = 0;
  for (int r = 0; r < 20; ++r) {
    for (double& x : in) x = u(g);
    for (double& x : par) x = u(g);
    p0::eval(in, par, o[0]), p200::eval(in, par, o[1]), p7::eval(in, par, o[2]), pd::eval(in, par, o[3]);
    p0::jacobian(in, par, j[0]), p200::jacobian(in, par, j[1]), p7::jacobian(in, par, j[2]), pd::jacobian(in, par, j[3]);
    for (int k = 1; k < 4; ++k) bad += std::memcmp(o[0], o[k], sizeof o[0]) != 0 || std::memcmp(j[0], j[k], sizeof j[0]) != 0;
  }
  std::printf("%d of 60 differ\n", bad);
  return bad != 0;
}
EOF
cat >"$tmp/c.c" <<'EOF'
#include "c0.h"
#include "c200.h"
#include "c7.h"
#include "cb200.h"
#include "f0.h"
#include "f200.h"
#include "f7.h"
#include <stdio.h>
#include <string.h>
static unsigned state = 12345u;
static double next(void) { state = state * 1103515245u + 12345u; return 0.1 + (double)(state >> 8) / 16777216.0; }
int main(void) {
  double in[c0_N_IN], par[c0_N_PAR], o[4][c0_N_OUT], j[4][c0_N_JAC];
  float fi[f0_N_IN], fp[f0_N_PAR], fo[3][f0_N_OUT], fj[3][f0_N_JAC];
  int bad = 0, r, i, k;
  for (r = 0; r < 20; ++r) {
    for (i = 0; i < c0_N_IN; ++i) in[i] = next();
    for (i = 0; i < c0_N_PAR; ++i) par[i] = next();
    for (i = 0; i < f0_N_IN; ++i) fi[i] = (float)next();
    for (i = 0; i < f0_N_PAR; ++i) fp[i] = (float)next();
    c0_eval(in, par, o[0]), c200_eval(in, par, o[1]), c7_eval(in, par, o[2]), cb200_eval(in, par, o[3]);
    c0_jacobian(in, par, j[0]), c200_jacobian(in, par, j[1]), c7_jacobian(in, par, j[2]), cb200_jacobian(in, par, j[3]);
    f0_eval(fi, fp, fo[0]), f200_eval(fi, fp, fo[1]), f7_eval(fi, fp, fo[2]);
    f0_jacobian(fi, fp, fj[0]), f200_jacobian(fi, fp, fj[1]), f7_jacobian(fi, fp, fj[2]);
    for (k = 1; k < 4; ++k) bad += memcmp(o[0], o[k], sizeof o[0]) != 0 || memcmp(j[0], j[k], sizeof j[0]) != 0;
    for (k = 1; k < 3; ++k) bad += memcmp(fo[0], fo[k], sizeof fo[0]) != 0 || memcmp(fj[0], fj[k], sizeof fj[0]) != 0;
  }
  printf("%d of 100 differ\n", bad);
  return bad != 0;
}
EOF
for cxx in g++ clang++; do
  if $cxx -std=c++17 $strict -I"$tmp" "$tmp/cpp.cpp" -o "$tmp/cpp" 2>"$tmp/err"; then
    out=$("$tmp/cpp") && pass "C++ ($cxx): parts of 200, 7 and the default equal one function bit for bit ($out)" \
      || fail "C++ ($cxx): $out"
  else
    fail "C++ ($cxx) does not compile strictly: $(head -3 "$tmp/err")"
  fi
done
for cc in gcc clang; do
  if $cc -std=c99 $strict -Wdouble-promotion -I"$tmp" "$tmp/c.c" -o "$tmp/c" -lm 2>"$tmp/err"; then
    out=$("$tmp/c") && pass "C double and float ($cc), two headers sharing parts: bit for bit ($out)" \
      || fail "C ($cc): $out"
  else
    fail "C ($cc) does not compile strictly: $(head -3 "$tmp/err")"
  fi
done

echo
if [ "$fails" -eq 0 ]; then echo "all part checks passed"; else echo "$fails part check(s) FAILED"; fi
[ "$fails" -eq 0 ]
