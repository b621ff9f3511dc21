#!/usr/bin/env bash
# Bad input: exit code 2, exactly one line on stderr naming the problem, and
# no file written.
set -u
tfgen=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fails=0
expect_error() {  # expect_error "pattern" args...
  local pattern=$1; shift
  local out="$tmp/out"; rm -rf "$out"
  "$tfgen" "$@" --out "$out" >"$tmp/stdout" 2>"$tmp/stderr"
  local rc=$? lines
  lines=$(wc -l <"$tmp/stderr")
  if [ $rc -ne 2 ] || [ "$lines" -ne 1 ] || ! grep -qiE -- "$pattern" "$tmp/stderr" \
     || [ -n "$(ls -A "$out" 2>/dev/null)" ]; then
    echo "FAIL: tfgen $* -> rc=$rc, stderr: $(cat "$tmp/stderr")"; fails=$((fails+1))
  else
    echo "ok: tfgen $* -> $(cat "$tmp/stderr")"
  fi
}
expect_error "rho 4 exceeds --n 3" --n 3 --rho 4
expect_error "rho must be at least 1" --n 3 --rho 0
expect_error "n must be at least 1" --n 0 --rho 1
expect_error "'a5' is not a coefficient" --n 3 --rho 3 --known a5=1
expect_error "'b0' is b_m" --n 3 --rho 3 --known b0=1
expect_error "malformed number" --n 3 --rho 3 --known a0=1.2.3
expect_error "not NAME=VALUE" --n 3 --rho 3 --known a0
expect_error "given twice" --n 3 --rho 3 --known a0=1,a0=2
expect_error "largest supported order" --n 11 --rho 1
expect_error "largest supported relative degree" --n 7 --rho 7
expect_error "not expected|unknown|--frobnicate" --n 3 --rho 3 --frobnicate
expect_error "could not be converted|invalid|--n" --n three --rho 3
expect_error "not 'ideal' or 'robust'" --n 3 --rho 3 --design fancy
expect_error "not a C identifier" --n 3 --rho 3 --name 3abc
expect_error "contradicts" --n 3 --rho 2 --m 0
expect_error "not an input of the control law" --n 3 --rho 3 --sensitivity zeta1
expect_error "expected 3" --n 3 --rho 3 --sensitivity eta1 --k 1,2
expect_error "malformed number" --n 3 --rho 3 --sensitivity eta1 --k 1,x,2
expect_error "not 'text' or 'json'" --n 3 --rho 3 --sensitivity eta1 --format xml
expect_error "not 'cpp' or 'c'" --n 3 --rho 3 --lang fortran
expect_error "not 'double' or 'float'" --n 3 --rho 3 --scalar half
expect_error "not 'euler' or 'rk4'" --n 3 --rho 3 --step midpoint
expect_error "not to --sensitivity" --n 3 --rho 3 --sensitivity eta1 --lang c
expect_error "not available for --design robust" --n 4 --rho 2 --design robust --lang c
expect_error "not available for --design robust" --n 4 --rho 2 --design robust --scalar float
expect_error "not available for --design robust" --n 4 --rho 2 --design robust --lang c --scalar float
# An output path that cannot be written: a regular file in the way.
touch "$tmp/file"
"$tfgen" --n 2 --rho 2 --out "$tmp/file/sub" 2>"$tmp/stderr"; rc=$?
if [ $rc -ne 2 ] || [ "$(wc -l <"$tmp/stderr")" -ne 1 ] || ! grep -q "cannot create output directory" "$tmp/stderr"; then
  echo "FAIL: unwritable output -> rc=$rc $(cat "$tmp/stderr")"; fails=$((fails+1))
else echo "ok: unwritable output -> $(cat "$tmp/stderr")"; fi
# A read-only directory (skipped when running as root, who can write anyway).
mkdir "$tmp/ro"; chmod 555 "$tmp/ro"
if [ "$(id -u)" -ne 0 ]; then
  "$tfgen" --n 2 --rho 2 --out "$tmp/ro" 2>"$tmp/stderr"; rc=$?
  if [ $rc -ne 2 ] || [ -n "$(ls -A "$tmp/ro")" ]; then echo "FAIL: read-only dir rc=$rc"; fails=$((fails+1)); fi
fi
# Help and version succeed.
"$tfgen" --help | grep -q "tfgen --n 3 --rho 3 --known a0=0 --out build/ctl" || { echo "FAIL: --help lacks the example"; fails=$((fails+1)); }
"$tfgen" --version | grep -qE "^tfgen [0-9]+\.[0-9]+\.[0-9]+$" || { echo "FAIL: --version"; fails=$((fails+1)); }
[ $fails -eq 0 ] && echo "all CLI error cases pass" || echo "$fails CLI error case(s) failed"
exit $((fails > 0))
